<?xml version="1.0"?>
<!-- rviz on a running stack (mission.launch headless:=false starts it too): arena, ground truth,
     every PnP method's pose, the EKF's pose and covariance, the camera with the detections. -->
<launch>
  <node pkg="rviz" type="rviz" name="rviz" args="-d $(find imav_launch)/imav.rviz"/>
</launch>
