cmake_minimum_required(VERSION 3.16)
project(imav_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib geometry_msgs visualization_msgs tf2_ros std_srvs
  diagnostic_msgs imav_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)

set(IMAV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
configure_file(include/imav_common/config_paths.h.in
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/imav_common/config_paths.h @ONLY)

catkin_package(
  INCLUDE_DIRS include ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
  LIBRARIES imav_common imav_common_ros
  CATKIN_DEPENDS roscpp nodelet geometry_msgs visualization_msgs tf2_ros std_srvs diagnostic_msgs imav_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS imav_common-extras.cmake
)
include(cmake/imav_common-extras.cmake.in)

# The ROS-free core: arena and camera models, SO(3), the process monitor's judgement.
add_library(imav_common src/arena.cc src/camera_model.cc src/process_monitor.cc src/so3.cc)
target_include_directories(imav_common PUBLIC include ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
  ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_common PUBLIC yaml-cpp)
imav_strict(imav_common)

# Glue shared by the stack's nodelets: message conversions, the module base.
add_library(imav_common_ros src/tf_conversions.cc src/arena_markers.cc src/landmark_conversion.cc src/module.cc
  src/param_reader.cc)
target_include_directories(imav_common_ros PUBLIC ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_common_ros PUBLIC imav_common ${catkin_LIBRARIES})
add_dependencies(imav_common_ros ${catkin_EXPORTED_TARGETS})
imav_strict(imav_common_ros)

# Nodelets: the arena as rviz markers, the camera mount as static tf, the process monitor.
add_library(imav_common_nodelets src/arena_markers_nodelet.cc src/camera_mount_tf_nodelet.cc
  src/process_monitor_nodelet.cc)
target_link_libraries(imav_common_nodelets imav_common_ros)
imav_strict(imav_common_nodelets)

# The arena, camera and mount as loaded here, as JSON, for imav_analysis (and any other language).
add_executable(imav_arena_json src/arena_json_main.cc)
target_link_libraries(imav_arena_json imav_common nlohmann_json::nlohmann_json)
imav_strict(imav_arena_json)

# A nodelet manager that loads the stack's nodelets itself (no loader processes).
add_executable(nodelet_stack src/nodelet_stack_main.cc)
target_include_directories(nodelet_stack PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(nodelet_stack ${catkin_LIBRARIES})
imav_strict(nodelet_stack)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(imav_common_test test/arena_test.cc test/camera_model_test.cc test/process_monitor_test.cc
    test/so3_test.cc)
  target_link_libraries(imav_common_test imav_common gtest_main)
  imav_strict(imav_common_test)

  catkin_add_gtest(imav_common_ros_test test/tf_conversions_test.cc test/landmark_conversion_test.cc)
  target_link_libraries(imav_common_ros_test imav_common_ros gtest_main)
  imav_strict(imav_common_ros_test)

  add_rostest_gtest(common_nodelets_rostest test/common_nodelets.test test/common_nodelets_rostest.cc)
  target_link_libraries(common_nodelets_rostest imav_common_ros)
  imav_strict(common_nodelets_rostest)

  add_rostest_gtest(param_reader_rostest test/param_reader.test test/param_reader_rostest.cc)
  target_link_libraries(param_reader_rostest imav_common_ros)
  add_dependencies(param_reader_rostest imav_common_nodelets nodelet_stack)
  imav_strict(param_reader_rostest)

  add_rostest_gtest(module_lifecycle_rostest test/module_lifecycle.test test/module_lifecycle_rostest.cc)
  target_link_libraries(module_lifecycle_rostest imav_common_ros)
  add_dependencies(module_lifecycle_rostest imav_common_nodelets)
  imav_strict(module_lifecycle_rostest)
endif()
