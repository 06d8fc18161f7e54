cmake_minimum_required(VERSION 3.16)
project(imav_sim)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib rosgraph_msgs std_msgs geometry_msgs
  sensor_msgs nav_msgs tf2 tf2_ros ardrone_autonomy imav_msgs imav_common imav_codec)
find_package(Eigen3 REQUIRED)
find_package(PkgConfig REQUIRED)
find_package(Threads REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_sim_render imav_sim
  CATKIN_DEPENDS roscpp nodelet rosgraph_msgs std_msgs geometry_msgs sensor_msgs nav_msgs tf2 tf2_ros
    ardrone_autonomy imav_msgs imav_common imav_codec
)

include(cmake/render.cmake)  # the OSMesa camera renderer: target imav_sim_render
include(cmake/sim.cmake)     # physics, on-board behaviour, sensors, nodelet: imav_sim, imav_sim_nodelets
