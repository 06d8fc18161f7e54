cmake_minimum_required(VERSION 3.16)
project(imav_mission)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs
  imav_msgs imav_common)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json REQUIRED)
# The campaign's Python library (src/imav_campaign), for the campaign tool and its Dask workers.
catkin_python_setup()

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_mission
  CATKIN_DEPENDS roscpp nodelet std_msgs std_srvs geometry_msgs nav_msgs sensor_msgs imav_msgs imav_common
)

# The ROS-free core: mission description, state machine, controller, verdict.
add_library(imav_mission src/controller.cc src/mission_spec.cc src/state_machine.cc src/result.cc)
target_include_directories(imav_mission PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_mission PUBLIC imav_common yaml-cpp PRIVATE nlohmann_json::nlohmann_json)
imav_strict(imav_mission)

# Glue: the mission nodelet.
add_library(imav_mission_nodelets src/mission_nodelet.cc src/mission_messages.cc src/step_source.cc)
target_include_directories(imav_mission_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_mission_nodelets imav_mission ${catkin_LIBRARIES})
add_dependencies(imav_mission_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_mission_nodelets)

find_package(benchmark REQUIRED)
add_executable(imav_mission_benchmark benchmarks/mission_benchmark.cc)
target_link_libraries(imav_mission_benchmark imav_mission benchmark::benchmark)
target_compile_definitions(imav_mission_benchmark PRIVATE IMAV_MISSION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
imav_strict(imav_mission_benchmark)

catkin_install_python(PROGRAMS scripts/campaign DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})


if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_mission_test test/controller_test.cc test/mission_spec_test.cc
    test/state_machine_test.cc test/result_test.cc)
  target_link_libraries(imav_mission_test imav_mission gtest_main)
  target_compile_definitions(imav_mission_test PRIVATE IMAV_MISSION_CONFIG_DIR="${PROJECT_SOURCE_DIR}/config")
  imav_strict(imav_mission_test)
  # The campaign on Dask (python3-pytest): its parts, then flights on a real `dask scheduler` and two
  # `dask worker` processes on loopback, a worker killed mid-flight, a sweep (about 90 s).
  catkin_run_tests_target("pytest" campaign "pytest-campaign.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/campaign --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-campaign.xml"
    WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
    DEPENDENCIES imav_mission_nodelets)
endif()
