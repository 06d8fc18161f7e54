cmake_minimum_required(VERSION 3.16)
project(imav_common)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib visualization_msgs imav_msgs)
find_package(Eigen3 REQUIRED)
find_package(yaml-cpp REQUIRED)

set(IMAV_CONFIG_DIR ${PROJECT_SOURCE_DIR}/config)
configure_file(include/imav_common/config_paths.h.in
  ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}/imav_common/config_paths.h @ONLY)

catkin_package(
  INCLUDE_DIRS include ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
  LIBRARIES imav_common
  CATKIN_DEPENDS roscpp nodelet visualization_msgs imav_msgs
  DEPENDS EIGEN3
  CFG_EXTRAS imav_common-extras.cmake
)
include(cmake/imav_common-extras.cmake.in)

# The ROS-free core: arena and camera models.
add_library(imav_common src/arena.cc src/camera_model.cc)
target_include_directories(imav_common PUBLIC include ${CATKIN_DEVEL_PREFIX}/${CATKIN_GLOBAL_INCLUDE_DESTINATION}
  ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_common PUBLIC yaml-cpp)
imav_strict(imav_common)

# Glue: the arena as rviz markers.
add_library(imav_common_nodelets src/arena_markers.cc src/arena_markers_nodelet.cc)
target_include_directories(imav_common_nodelets PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_common_nodelets imav_common ${catkin_LIBRARIES})
add_dependencies(imav_common_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_common_nodelets)

if(CATKIN_ENABLE_TESTING)
  find_package(rostest REQUIRED)
  catkin_add_gtest(imav_common_test test/arena_test.cc test/camera_model_test.cc)
  target_link_libraries(imav_common_test imav_common gtest_main)
  imav_strict(imav_common_test)

  add_rostest_gtest(arena_markers_rostest test/arena_markers.test test/arena_markers_rostest.cc)
  target_include_directories(arena_markers_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(arena_markers_rostest imav_common ${catkin_LIBRARIES})
  add_dependencies(arena_markers_rostest ${catkin_EXPORTED_TARGETS})
  imav_strict(arena_markers_rostest)
endif()
