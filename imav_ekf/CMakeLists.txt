cmake_minimum_required(VERSION 3.16)
project(imav_ekf)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib geometry_msgs sensor_msgs nav_msgs tf2_ros
  imav_msgs imav_common)
find_package(Eigen3 REQUIRED)
find_package(benchmark REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_ekf imav_ekf_ros
  CATKIN_DEPENDS roscpp nodelet geometry_msgs sensor_msgs nav_msgs tf2_ros imav_msgs imav_common
  DEPENDS EIGEN3
)

# The ROS-free core: the filter, its models and its history.
add_library(imav_ekf src/attitude_init.cc src/filter.cc src/measurements.cc src/params.cc src/propagation.cc
  src/state.cc src/updates.cc)
target_include_directories(imav_ekf PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_ekf PUBLIC imav_common)
imav_strict(imav_ekf)

# Glue: message conversions and parameters, then the nodelet.
add_library(imav_ekf_ros src/conversions.cc src/params_ros.cc)
target_include_directories(imav_ekf_ros PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_ekf_ros PUBLIC imav_ekf ${catkin_LIBRARIES})
add_dependencies(imav_ekf_ros ${catkin_EXPORTED_TARGETS})
imav_strict(imav_ekf_ros)

add_library(imav_ekf_nodelets src/ekf_nodelet.cc)
target_link_libraries(imav_ekf_nodelets imav_ekf_ros)
imav_strict(imav_ekf_nodelets)

# Benchmark: prediction, pose update, delayed pose with re-propagation.
add_executable(imav_ekf_benchmark benchmarks/filter_benchmark.cc)
target_link_libraries(imav_ekf_benchmark imav_ekf benchmark::benchmark)
imav_strict(imav_ekf_benchmark)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_ekf_test test/models_test.cc test/history_test.cc test/lifecycle_test.cc
    test/consistency_test.cc test/synthetic.cc)
  target_link_libraries(imav_ekf_test imav_ekf gtest_main)
  imav_strict(imav_ekf_test)

  catkin_add_gtest(imav_ekf_ros_test test/conversions_test.cc)
  target_link_libraries(imav_ekf_ros_test imav_ekf_ros gtest_main)
  imav_strict(imav_ekf_ros_test)

  find_package(rostest REQUIRED)
  add_rostest_gtest(ekf_nodelet_rostest test/ekf_nodelet.test test/ekf_nodelet_rostest.cc)
  target_link_libraries(ekf_nodelet_rostest imav_ekf_ros)
  imav_strict(ekf_nodelet_rostest)

  # On the real pipeline (simulator, detector, PnP as nodelets): a hover-and-move flight. Only
  # where those packages are part of the build (a whitelist build of imav_ekf alone skips it).
  if(TARGET imav_sim_nodelets AND TARGET imav_detector_nodelets AND TARGET imav_pnp_nodelets)
    add_rostest_gtest(ekf_pipeline_rostest test/ekf_pipeline.test test/ekf_pipeline_rostest.cc)
    target_link_libraries(ekf_pipeline_rostest ${catkin_LIBRARIES})
    target_include_directories(ekf_pipeline_rostest PRIVATE ${catkin_INCLUDE_DIRS} ${EIGEN3_INCLUDE_DIR})
    add_dependencies(ekf_pipeline_rostest ${catkin_EXPORTED_TARGETS} imav_ekf_nodelets imav_sim_nodelets
      imav_detector_nodelets imav_pnp_nodelets imav_common_nodelets)
    imav_strict(ekf_pipeline_rostest)
  else()
    message(STATUS "imav_ekf: imav_sim, imav_detector or imav_pnp not in this build: no pipeline rostest")
  endif()
endif()
