<?xml version="1.0"?>
<package format="2">
  <name>imav_sim</name>
  <version>0.1.0</version>
  <description>An ODE-physics AR.Drone 2.0 simulator with an OSMesa front camera, IMU, altimeter, ground truth and lockstep sim time.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>rosgraph_msgs</depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>ardrone_autonomy</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <depend>imav_codec</depend>
  <depend>eigen</depend>
  <depend>libode-dev</depend>
  <depend>libosmesa6-dev</depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
