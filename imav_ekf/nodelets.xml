<library path="lib/libimav_ekf_nodelets">
  <class name="imav_ekf/Ekf" type="imav::ekf::EkfNodelet" base_class_type="nodelet::Nodelet">
    <description>The 15-state error-state EKF: IMU prediction, PnP pose, sonar altitude and navdata velocity updates; publishes ekf/odom, ekf/status, ekf/innovations and tf.</description>
  </class>
</library>
