<?xml version="1.0"?>
<!-- The flight stack on a real AR.Drone 2.0 through the ardrone_autonomy driver, on the wall clock:
       roslaunch imav_launch drone.launch [entry:=door] [result:=FILE.json]
     Start the driver first, on the machine's network behind scripts/ros_firewall.sh, with its
     navdata at the drone's full rate:
       rosrun ardrone_autonomy ardrone_driver _navdata_demo:=False _realtime_navdata:=True
     (at its default 50 Hz loop rate the IMU's samples alias the rotor vibration to a few hertz,
     which the EKF takes for motion: mission.launch's realtime_navdata:=false shows what it does). Consumes exactly the driver's topics: ardrone/image_raw and
     ardrone/camera_info (stamped on arrival), ardrone/imu, ardrone/navdata (ardrone_autonomy/Navdata);
     commands cmd_vel (tilt fractions) and ardrone/takeoff, ardrone/land, ardrone/reset (Empty).
     Only the safety gate (imav_driver/Safety) commands the driver; the mission's commands go
     through it (autonomy/*). A pilot takes over by publishing on cmd_vel_manual and hands back with
       rosservice call /safety/release_manual
     The mission steps on each frame through the pipeline and on a 30 Hz timer; altitude comes from
     navdata's altd (the driver has no sonar topic). No simulator: nothing reads ground truth. -->
<launch>
  <arg name="entry" default="window" doc="the preferred entry, window or door"/>
  <arg name="result" default="" doc="where the mission writes its result JSON; empty: nowhere"/>
  <arg name="arena_file" default="$(find imav_common)/config/arena.yaml" doc="the arena: landmarks, mission and geofence"/>
  <arg name="mission_file" default="$(find imav_mission)/config/mission.yaml"/>
  <arg name="exit_when_done" default="false" doc="false: the stack (and its safety gate) stays up after the mission"/>
  <arg name="pnp_method" default="refined"/>
  <arg name="altitude_from_altd" default="true" doc="the EKF's altitude from navdata altd (the driver has no sonar topic); false: none"/>
  <!-- Safety -->
  <arg name="watchdog_s" default="1.0" doc="no image or navdata for this long: hover"/>
  <arg name="hover_s" default="2.0" doc="then, still missing after this long: land"/>
  <arg name="battery_floor" default="20.0" doc="percent: below it the drone lands (and will not take off)"/>
  <arg name="fence_margin" default="2.0" doc="m around the arena (behind the take-off point, beside the house)"/>

  <param name="/use_sim_time" value="false"/>

  <!-- One process, one worker thread (the pipeline is a chain per frame). The driver's names are
       remapped onto the pipeline's: its active camera for the front one, the adapter's navdata for
       the driver's own, the mission's commands to the safety gate; the simulator's ground truth
       and collisions lead nowhere. -->
  <node pkg="imav_common" type="nodelet_stack" name="drone_manager" output="screen" required="true">
    <param name="num_worker_threads" value="1"/>
    <rosparam param="nodelets">
      - {name: camera_mount_tf, type: imav_common/CameraMountTf}
      - {name: adapter, type: imav_driver/DriverAdapter}
      - {name: safety, type: imav_driver/Safety}
      - {name: detector, type: imav_detector/Detector,
         remap: {ardrone/front/image_raw: ardrone/image_raw, ardrone/front/camera_info: ardrone/camera_info}}
      - {name: pnp, type: imav_pnp/Pnp, remap: {ardrone/front/camera_info: ardrone/camera_info}}
      - {name: ekf, type: imav_ekf/Ekf, remap: {ardrone/navdata: adapter/navdata}}
      - {name: mission, type: imav_mission/Mission,
         remap: {ardrone/navdata: adapter/navdata, ardrone/front/camera_info: ardrone/camera_info,
                 cmd_vel: autonomy/cmd_vel, ardrone/takeoff: autonomy/takeoff, ardrone/land: autonomy/land,
                 ground_truth/state: drone/no_ground_truth, sim/collision: drone/no_collisions}}
      - {name: monitor, type: imav_common/ProcessMonitor}
    </rosparam>
  </node>

  <group ns="camera_mount_tf">
    <param name="camera_mount_file" value="$(find imav_common)/config/front_camera_mount.yaml"/>
  </group>
  <group ns="adapter">
    <param name="altitude_from_altd" value="$(arg altitude_from_altd)"/>
  </group>
  <group ns="safety">
    <param name="arena_file" value="$(arg arena_file)"/>
    <param name="watchdog_s" value="$(arg watchdog_s)"/>
    <param name="hover_s" value="$(arg hover_s)"/>
    <param name="battery_floor" value="$(arg battery_floor)"/>
    <param name="fence_margin" value="$(arg fence_margin)"/>
  </group>
  <group ns="pnp">
    <param name="arena_file" value="$(arg arena_file)"/>
    <rosparam param="methods" subst_value="true">[$(arg pnp_method)]</rosparam>
  </group>
  <group ns="ekf">
    <!-- The driver's interface: stamps on arrival, the delays tum_ardrone measured. -->
    <rosparam file="$(find imav_ekf)/config/ardrone2.yaml"/>
    <param name="pnp_method" value="$(arg pnp_method)"/>
  </group>
  <group ns="mission">
    <param name="arena_file" value="$(arg arena_file)"/>
    <param name="mission_file" value="$(arg mission_file)"/>
    <param name="result_file" value="$(arg result)"/>
    <param name="pose_source" value="ekf"/>
    <param name="entry" value="$(arg entry)"/>
    <param name="lockstep" value="false"/>
    <param name="control_rate" value="30.0"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <!-- The SDK's indoor defaults; set the driver's euler_angle_max, control_vz_max and
         control_yaw to the same. -->
    <param name="max_tilt_deg" value="12.0"/>
    <param name="max_vz" value="0.7"/>
    <param name="max_yaw_rate_deg" value="100.0"/>
  </group>
</launch>
