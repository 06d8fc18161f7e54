<?xml version="1.0"?>
<package format="2">
  <name>imav_calibrate</name>
  <version>0.1.0</version>
  <description>Calibrates the front camera (intrinsics, plumb_bob distortion, mount rotation) from a recorded flight by bundle adjustment in Ceres over the detected corners of the arena's frames.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>imav_common</depend>
  <depend>imav_msgs</depend>
  <depend>rosbag</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>libceres-dev</depend>
  <depend>libopencv-dev</depend>
  <depend>eigen</depend>
</package>
