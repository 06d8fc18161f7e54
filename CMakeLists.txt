# The repository root is the catkin source space: this file replaces the usual
# symlink to catkin's toplevel.cmake, so a fresh clone builds as it is.
cmake_minimum_required(VERSION 3.16)
project(imav_workspace)

set(CATKIN_TOPLEVEL TRUE)
set(CATKIN_TOPLEVEL_FIND_PACKAGE TRUE)
find_package(catkin REQUIRED NO_POLICY_SCOPE)
unset(CATKIN_TOPLEVEL_FIND_PACKAGE)

# The driver's message package: ours only where the driver's own is absent.
include(${CMAKE_CURRENT_SOURCE_DIR}/cmake/driver_messages.cmake)
imav_driver_messages(${CMAKE_CURRENT_SOURCE_DIR}/src/ardrone_autonomy)

catkin_workspace()
