<library path="lib/libimav_driver_nodelets">
  <class name="imav_driver/DriverAdapter" type="imav::driver::DriverAdapterNodelet" base_class_type="nodelet::Nodelet">
    <description>The ardrone_autonomy driver's navdata into the stack's navdata and altitude.</description>
  </class>
  <class name="imav_driver/Safety" type="imav::driver::SafetyNodelet" base_class_type="nodelet::Nodelet">
    <description>Between the mission and the driver: geofence, watchdog, battery floor, manual override, no reset in flight.</description>
  </class>
</library>
