<?xml version="1.0"?>
<package format="2">
  <name>imav_codec</name>
  <version>0.1.0</version>
  <description>The AR.Drone 2.0's H.264 video link in software: libavcodec's libx264 encoder and h264 decoder behind one small ROS-free API, with packet drops, for the simulator's ardrone2 profile and the detector's test imagery.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <!-- imav_strict() only: the library itself uses no ROS -->
  <build_depend>imav_common</build_depend>
  <build_depend>pkg-config</build_depend>
  <depend>libavcodec-dev</depend>
  <depend>libavutil-dev</depend>
  <build_depend>libbenchmark-dev</build_depend>
</package>
