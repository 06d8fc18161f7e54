# The simulator: ROS-free core (physics, on-board controller, sensors, ground truth) as imav_sim,
# the nodelet as imav_sim_nodelets, their tests and benchmarks. Included by imav_sim's CMakeLists.txt.

add_library(imav_sim
  src/corner_truth.cc
  src/distractors.cc
  src/firmware.cc
  src/physics.cc
  src/reference_model.cc
  src/sensor_link.cc
  src/sensor_profile.cc
  src/sensors.cc
  src/simulator.cc)
target_include_directories(imav_sim PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_sim PUBLIC imav_common PRIVATE PkgConfig::ODE imav_codec)
imav_strict(imav_sim)

# Glue: the simulator nodelet (message conversions, parameters, the sim thread).
add_library(imav_sim_nodelets src/ros_conversions.cc src/simulator_params.cc src/simulator_nodelet.cc)
target_include_directories(imav_sim_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_sim_nodelets imav_sim imav_sim_render ${catkin_LIBRARIES})
add_dependencies(imav_sim_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_sim_nodelets)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_sim_test
    test/corner_truth_test.cc
    test/determinism_test.cc
    test/firmware_test.cc
    test/physics_test.cc
    test/sensor_link_test.cc
    test/sensors_test.cc)
  target_link_libraries(imav_sim_test imav_sim imav_sim_render gtest_main)
  imav_strict(imav_sim_test)

  find_package(rostest REQUIRED)
  add_rostest_gtest(simulator_interface_rostest test/simulator_interface.test test/simulator_interface_rostest.cc)
  target_include_directories(simulator_interface_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(simulator_interface_rostest ${catkin_LIBRARIES})
  add_dependencies(simulator_interface_rostest ${catkin_EXPORTED_TARGETS} imav_sim_nodelets)
  imav_strict(simulator_interface_rostest)

  add_rostest_gtest(simulator_latency_rostest test/simulator_latency_0.test test/simulator_latency_rostest.cc)
  add_rostest(test/simulator_latency_1.test DEPENDENCIES simulator_latency_rostest)
  target_include_directories(simulator_latency_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(simulator_latency_rostest ${catkin_LIBRARIES})
  add_dependencies(simulator_latency_rostest ${catkin_EXPORTED_TARGETS} imav_sim_nodelets)
  imav_strict(simulator_latency_rostest)

  add_rostest_gtest(simulator_bad_input_rostest test/simulator_bad_input.test test/simulator_bad_input_rostest.cc)
  target_include_directories(simulator_bad_input_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(simulator_bad_input_rostest ${catkin_LIBRARIES})
  add_dependencies(simulator_bad_input_rostest ${catkin_EXPORTED_TARGETS} imav_sim_nodelets)
  imav_strict(simulator_bad_input_rostest)
endif()

# Benchmarks: per-step costs (Google Benchmark) and the whole core's real-time factor.
find_package(benchmark REQUIRED)
add_executable(imav_sim_benchmark benchmarks/sim_benchmark.cc)
target_link_libraries(imav_sim_benchmark imav_sim benchmark::benchmark)
imav_strict(imav_sim_benchmark)

add_executable(imav_sim_rtf benchmarks/sim_rtf_main.cc)
target_link_libraries(imav_sim_rtf imav_sim imav_sim_render)
imav_strict(imav_sim_rtf)

# The nodelet's real-time factor with one subscriber to every topic (benchmarks/sim_rtf.launch):
# a benchmark-only nodelet, loaded beside the simulator or standalone.
add_library(imav_sim_probe_nodelet benchmarks/topic_probe_nodelet.cc)
target_include_directories(imav_sim_probe_nodelet PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_sim_probe_nodelet imav_common ${catkin_LIBRARIES})
add_dependencies(imav_sim_probe_nodelet ${catkin_EXPORTED_TARGETS})
imav_strict(imav_sim_probe_nodelet)
