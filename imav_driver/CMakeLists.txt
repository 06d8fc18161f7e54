cmake_minimum_required(VERSION 3.16)
project(imav_driver)

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()

find_package(catkin REQUIRED COMPONENTS roscpp nodelet pluginlib std_msgs std_srvs sensor_msgs nav_msgs
  ardrone_autonomy imav_msgs imav_common)
find_package(Eigen3 REQUIRED)

catkin_package(
  INCLUDE_DIRS include
  LIBRARIES imav_driver
  CATKIN_DEPENDS roscpp nodelet std_msgs std_srvs sensor_msgs nav_msgs ardrone_autonomy imav_msgs imav_common
)

# The ROS-free core.
add_library(imav_driver src/navdata_adapter.cc src/safety_gate.cc)
target_include_directories(imav_driver PUBLIC include ${EIGEN3_INCLUDE_DIR})
target_link_libraries(imav_driver PUBLIC imav_common)
imav_strict(imav_driver)

# Glue: the nodelets.
add_library(imav_driver_nodelets src/driver_adapter_nodelet.cc src/safety_nodelet.cc)
target_include_directories(imav_driver_nodelets PRIVATE include ${catkin_INCLUDE_DIRS})
target_link_libraries(imav_driver_nodelets imav_driver ${catkin_LIBRARIES})
add_dependencies(imav_driver_nodelets ${catkin_EXPORTED_TARGETS})
imav_strict(imav_driver_nodelets)

if(CATKIN_ENABLE_TESTING)
  catkin_add_gtest(imav_driver_test test/navdata_adapter_test.cc test/safety_gate_test.cc)
  target_link_libraries(imav_driver_test imav_driver gtest_main)
  imav_strict(imav_driver_test)
  # The driver's message: its md5sum, and ours stepping aside for the driver's own package.
  catkin_add_gtest(imav_driver_messages_test test/driver_messages_test.cc)
  target_include_directories(imav_driver_messages_test PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(imav_driver_messages_test ${catkin_LIBRARIES} gtest_main)
  add_dependencies(imav_driver_messages_test ${catkin_EXPORTED_TARGETS})
  target_compile_definitions(imav_driver_messages_test PRIVATE
    IMAV_SOURCE_ROOT="${CMAKE_SOURCE_DIR}" IMAV_DEVEL_PREFIX="${CATKIN_DEVEL_PREFIX}")
  imav_strict(imav_driver_messages_test)
  find_package(rostest REQUIRED)
  add_rostest_gtest(driver_adapter_rostest test/driver_adapter.test test/driver_adapter_rostest.cc)
  target_include_directories(driver_adapter_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(driver_adapter_rostest ${catkin_LIBRARIES})
  add_dependencies(driver_adapter_rostest imav_driver_nodelets ${catkin_EXPORTED_TARGETS})
  imav_strict(driver_adapter_rostest)
  add_rostest_gtest(safety_rostest test/safety.test test/safety_rostest.cc)
  target_include_directories(safety_rostest PRIVATE ${catkin_INCLUDE_DIRS})
  target_link_libraries(safety_rostest ${catkin_LIBRARIES})
  add_dependencies(safety_rostest imav_driver_nodelets ${catkin_EXPORTED_TARGETS})
  imav_strict(safety_rostest)
endif()
