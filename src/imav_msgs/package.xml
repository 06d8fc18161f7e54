<?xml version="1.0"?>
<package format="2">
  <name>imav_msgs</name>
  <version>0.1.0</version>
  <description>Messages of the IMAV 2016 monocular navigation stack.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
