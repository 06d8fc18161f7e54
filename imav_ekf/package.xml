<?xml version="1.0"?>
<package format="2">
  <name>imav_ekf</name>
  <version>0.1.0</version>
  <description>An IMU-driven 15-state error-state EKF fusing PnP poses, ultrasound altitude and on-board velocity, with a delayed-measurement history and chi-square gating.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>nav_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <depend>eigen</depend>
  <build_depend>libbenchmark-dev</build_depend>
  <test_depend>rostest</test_depend>
  <!-- the pipeline rostest runs them as nodelets -->
  <test_depend>imav_sim</test_depend>
  <test_depend>imav_detector</test_depend>
  <test_depend>imav_pnp</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
