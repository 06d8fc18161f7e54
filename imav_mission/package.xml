<?xml version="1.0"?>
<package format="2">
  <name>imav_mission</name>
  <version>0.1.0</version>
  <description>The IMAV 2016 indoor mission: a YAML-described behaviour sequence run by an explicit state machine, a cascaded position controller producing AR.Drone cmd_vel fractions, the mission nodelet and the campaign tool.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <depend>eigen</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json3-dev</depend>
  <build_depend>libbenchmark-dev</build_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-distributed</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
