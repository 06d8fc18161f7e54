<?xml version="1.0"?>
<package format="2">
  <name>imav_driver</name>
  <version>0.1.0</version>
  <description>The stack on the real AR.Drone driver (ardrone_autonomy): navdata adapter and flight safety.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>eigen</depend>
  <depend>ardrone_autonomy</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
