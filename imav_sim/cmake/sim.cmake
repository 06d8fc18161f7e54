# The simulator: ROS-free core (physics, on-board controller, sensors, ground truth) as imav_sim,
# the nodelet as imav_sim_nodelets, their tests and benchmarks. Included by imav_sim's CMakeLists.txt.

add_library(imav_sim
  src/corner_truth.cc
  src/distractors.cc
  src/firmware.cc
  src/physics.cc
  src/reference_model.cc
  src/sensors.cc
  src/simulator.cc)
target_include_directories(imav_sim PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_sim PUBLIC imav_common PRIVATE PkgConfig::ODE)
imav_strict(imav_sim)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_sim_test
    test/corner_truth_test.cc
    test/determinism_test.cc
    test/firmware_test.cc
    test/physics_test.cc
    test/sensors_test.cc)
  target_link_libraries(imav_sim_test imav_sim imav_sim_render gtest_main)
  imav_strict(imav_sim_test)
endif()
