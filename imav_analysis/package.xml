<?xml version="1.0"?>
<package format="2">
  <name>imav_analysis</name>
  <version>0.1.0</version>
  <description>Bag analysis for the IMAV stack: every PnP method and the EKF against ground truth (the paper's Table I and Figures 3 and 5), the detector's corner error, the Cramér-Rao bound, TUM export and threshold checks.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>python3-setuptools</build_depend>
  <depend>imav_msgs</depend>
  <exec_depend>imav_common</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rospkg</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>imav_common</test_depend>
</package>
