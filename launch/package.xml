<?xml version="1.0"?>
<package format="2">
  <name>imav_launch</name>
  <version>0.1.0</version>
  <description>Launch files of the IMAV stack (the full mission in one nodelet manager, rviz), their checks, and the end-to-end mission rostests.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <exec_depend>nodelet</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>imav_common</exec_depend>
  <exec_depend>imav_sim</exec_depend>
  <exec_depend>imav_detector</exec_depend>
  <exec_depend>imav_pnp</exec_depend>
  <exec_depend>imav_ekf</exec_depend>
  <exec_depend>imav_mission</exec_depend>
  <exec_depend>imav_driver</exec_depend>
  <test_depend>roslaunch</test_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rospy</test_depend>
  <test_depend>imav_msgs</test_depend>
  <test_depend>imav_analysis</test_depend>
</package>
