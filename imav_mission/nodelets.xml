<library path="lib/libimav_mission_nodelets">
  <class name="imav_mission/Mission" type="imav::mission::MissionNodelet" base_class_type="nodelet::Nodelet">
    <description>Runs the IMAV mission: state machine and position controller, lockstep ack, result JSON.</description>
  </class>
</library>
