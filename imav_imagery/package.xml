<?xml version="1.0"?>
<package format="2">
  <name>imav_imagery</name>
  <version>0.1.0</version>
  <description>Test imagery for the detector from a generator that shares nothing with imav_sim: a supersampled CPU ray caster of the arena's façade (textured, lit, with distractors and occluders), a camera model of its own with ground truth from cv::projectPoints, and camera effects (blur, noise, vignetting, white balance, Bayer, JPEG; H.264 through imav_codec in a library apart). A ROS-free library and the imav_imagery tool.</description>
  <maintainer email="imav@example.com">IMAV stack developers</maintainer>
  <license>BSD-3-Clause</license>
  <buildtool_depend>catkin</buildtool_depend>
  <depend>imav_codec</depend>
  <depend>eigen</depend>
  <depend>libopencv-dev</depend>
  <depend>yaml-cpp</depend>
  <depend>nlohmann-json3-dev</depend>
</package>
