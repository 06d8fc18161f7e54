<?xml version="1.0"?>
<package format="2">
  <name>imav_pnp</name>
  <version>0.1.0</version>
  <description>PnP on the door and window corners: the paper's methods (OpenCV iterative, EPnP, RPnP), planar solvers (IPPE, SQPnP) and a maximum-likelihood refinement with covariance; a nodelet running them side by side and the pnp_solve tool.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>geometry_msgs</depend>
  <depend>sensor_msgs</depend>
  <depend>tf2</depend>
  <depend>tf2_ros</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json3-dev</depend>
  <build_depend>libbenchmark-dev</build_depend>
  <test_depend>rostest</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
