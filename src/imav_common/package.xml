<?xml version="1.0"?>
<package format="2">
  <name>imav_common</name>
  <version>0.1.0</version>
  <description>The arena and camera models, frame and topic names: the stack's single source of truth.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>visualization_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>std_srvs</depend>
  <depend>diagnostic_msgs</depend>
  <depend>imav_msgs</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json3-dev</depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
