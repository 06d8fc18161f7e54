<?xml version="1.0"?>
<package format="2">
  <name>imav_detector</name>
  <version>0.1.0</version>
  <description>Door and window frame detection (the paper's opponent-colour and shape filters) with subpixel, ordered outer corners: a ROS-free library, a nodelet and the detect_landmarks tool.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>nodelet</depend>
  <depend>pluginlib</depend>
  <depend>sensor_msgs</depend>
  <depend>cv_bridge</depend>
  <depend>imav_msgs</depend>
  <depend>imav_common</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>nlohmann-json3-dev</depend>
  <build_depend>libbenchmark-dev</build_depend>
  <test_depend>rostest</test_depend>
  <test_depend>imav_sim</test_depend>
  <test_depend>imav_imagery</test_depend>
  <export>
    <nodelet plugin="${prefix}/nodelets.xml"/>
  </export>
</package>
