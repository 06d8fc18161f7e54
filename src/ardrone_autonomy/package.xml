<?xml version="1.0"?>
<package format="2">
  <name>ardrone_autonomy</name>
  <version>1.4.1</version>
  <description>The AR.Drone driver's Navdata message, as ardrone_autonomy 1.4.1 defines it, for a
    workspace without the driver (the driver's own package replaces this one where present).</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
