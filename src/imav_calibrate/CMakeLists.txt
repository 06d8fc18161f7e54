cmake_minimum_required(VERSION 3.16)
project(imav_calibrate)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS imav_common imav_msgs rosbag nav_msgs sensor_msgs)
find_package(Ceres REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core calib3d)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_calibrate
  CATKIN_DEPENDS imav_common imav_msgs rosbag nav_msgs sensor_msgs
)

# The ROS-free core: the bundle adjustment over a flight's corners.
add_library(imav_calibrate src/bundle.cc)
target_include_directories(imav_calibrate PUBLIC include ${catkin_INCLUDE_DIRS} PRIVATE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(imav_calibrate PUBLIC imav_common PRIVATE Ceres::ceres ${OpenCV_LIBS})
imav_strict(imav_calibrate)

# The tool: a recorded bag in, a camera_info YAML out.
add_executable(imav_calibrate_tool src/bag_frames.cc src/imav_calibrate_main.cc)
set_target_properties(imav_calibrate_tool PROPERTIES OUTPUT_NAME imav_calibrate)
target_link_libraries(imav_calibrate_tool imav_calibrate ${catkin_LIBRARIES})
add_dependencies(imav_calibrate_tool ${catkin_EXPORTED_TARGETS})
imav_strict(imav_calibrate_tool)

install(TARGETS imav_calibrate imav_calibrate_tool
  ARCHIVE DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION}
  RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_calibrate_test test/bundle_test.cc)
  target_include_directories(imav_calibrate_test PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(imav_calibrate_test imav_calibrate ${OpenCV_LIBS} gtest_main)
  imav_strict(imav_calibrate_test)

  # On a rendered flight (flies the manoeuvre under ardrone2, then calibrates): catkin 0.8 has no
  # pytest macro.
  catkin_run_tests_target("pytest" flight_calibration "pytest-flight_calibration.xml"
    COMMAND "/usr/bin/python3 -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/test/test_flight_calibration.py --junitxml=${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-flight_calibration.xml"
    DEPENDENCIES imav_calibrate_tool true_lens)
endif()
