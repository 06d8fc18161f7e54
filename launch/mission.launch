<?xml version="1.0"?>
<!-- The full IMAV 2016 mission, headless by default, ending by itself when the mission ends:
       roslaunch launch/mission.launch headless:=true seed:=N start_x:=X start_y:=Y start_yaw:=YAW
                 pose_source:=ekf result:=FILE.json
     Simulator, camera mount tf, arena markers, detector, PnP, EKF and mission run as nodelets in ONE
     manager, so images and detections pass between them as shared pointers (zero copy). -->
<launch>
  <!-- The run -->
  <arg name="headless" default="true" doc="false: also start rviz (launch/rviz.launch)"/>
  <arg name="seed" default="1" doc="the simulator's random seed: with lockstep, the whole closed loop repeats its flight bit for bit for a seed"/>
  <arg name="start_x" default="0.0" doc="take-off position, world metres (the façade is at x = 10)"/>
  <arg name="start_y" default="0.0"/>
  <arg name="start_yaw" default="0.0" doc="take-off yaw, degrees (counter-clockwise from +x); 0 faces the façade"/>
  <arg name="pose_source" default="ekf" doc="ekf (the estimate) or ground_truth (benchmarks only: the mission flies on the true pose)"/>
  <arg name="entry" default="window" doc="the preferred entry, window or door (the mission falls back to the other when it is not seen)"/>
  <arg name="result" default="" doc="where the mission writes its result JSON; empty: nowhere"/>
  <arg name="mission_file" default="$(find imav_mission)/config/mission.yaml"/>
  <arg name="exit_when_done" default="true" doc="the mission shuts the launch down when it ends (rostests set false)"/>
  <!-- The sensors -->
  <arg name="sensor_profile" default="ideal" doc="ideal (every stream at the instant it describes, at once) or ardrone2 (the real drone through its driver: late, stamped on arrival); the EKF loads the matching interface file, imav_ekf/config/PROFILE.yaml"/>
  <arg name="realtime_navdata" default="false" doc="as the driver's option of that name: navdata and its IMU at the drone's 200 Hz instead of the driver's 50 Hz loop rate (under ardrone2; ideal is at 200 Hz already). At 50 Hz the IMU's samples alias the rotor vibration to a few hertz, which the EKF takes for motion"/>
  <arg name="lens" default="" doc="the simulated camera's true lens (camera_info stays our calibration): empty = the profile's (ideal nominal, ardrone2 drawn per flight from the seed), nominal, drawn, or driver_published (ardrone_autonomy's published calibration: a stress case)"/>
  <!-- Estimation -->
  <arg name="pnp_methods" default="[iterative, epnp, rpnp, refined]" doc="the PnP methods run side by side on every frame (a YAML list)"/>
  <arg name="pnp_method" default="refined" doc="the PnP method whose pose the EKF fuses (one of pnp_methods)"/>
  <!-- The world -->
  <arg name="ambient" default="0.55" doc="ambient light, fraction of full (0.0 with sun 0.0: darkness)"/>
  <arg name="sun" default="0.45" doc="directional light, fraction of full"/>
  <arg name="exposure" default="1.0" doc="gain on the final image"/>
  <arg name="image_noise" default="2.0" doc="camera sensor noise, grey levels (one sigma)"/>
  <arg name="camera_cut_time" default="-1" doc="sim seconds after which the camera stream stops; negative: never"/>
  <arg name="faults" default="" doc="simulator faults: a name from imav_sim/config/faults (camera_freeze_2s, ...) or a YAML file's path; empty: none"/>
  <arg name="sim_params" default="{}" doc="further simulator parameters as a YAML dict, given last, e.g. &quot;{frame_drop_rate: 0.1}&quot;"/>
  <!-- Time -->
  <arg name="lockstep" default="true" doc="true: the simulator waits for the mission's ack every frame (deterministic); false: free running, and the mission steps on a timer of its own (as on a real drone)"/>
  <arg name="real_time_factor" default="1.0" doc="free running only: 1 = real time, 0 = as fast as possible"/>
  <arg name="command_latency_frames" default="1" doc="lockstep only: 1 = the mission's answer to a frame acts one camera period (33 ms) later, as a real link's latency would have it, and the simulator steps that period while the stack thinks (twice as fast on two cores); 0 = it acts at once"/>
  <!-- Recording -->
  <arg name="record" default="false" doc="record a rosbag of the stack's topics"/>
  <arg name="bag" default="$(optenv PWD /tmp)/imav_mission.bag" doc="where record:=true writes the bag"/>
  <arg name="record_images" default="false" doc="also record the camera images (large)"/>
  <arg name="record_topics" default="/clock /tf /tf_static /cmd_vel /ardrone/takeoff /ardrone/land /ardrone/imu
    /ardrone/navdata /ardrone/sonar_height /ardrone/front/camera_info /ground_truth/state /ground_truth/corners
    /ground_truth/image_time /sim/collision /detector/landmarks /pnp/frame /ekf/odom /ekf/status /mission/state /arena/markers"
    doc="what record:=true records, by name (pnp/frame holds every method's estimate); /sim/tick is always recorded, last"/>

  <param name="/use_sim_time" value="true"/>

  <!-- One worker thread: the callbacks of all nodelets run one at a time, in the order their
       messages were published, so with the lockstep handshake (docs/architecture.md) a seed
       repeats its flight bit for bit (launch/test/mission_repeat.test). The pipeline is a chain
       within each frame anyway, so more threads would only add nondeterminism. required: when the
       mission ends it shuts the manager down, which ends the whole launch. nodelet_stack loads
       the nodelets itself, in this order: no loader process per nodelet, each subscribing to the
       200 Hz /clock. Every nodelet but the monitor is a module (imav_common/ros/module.h); the
       monitor watches their alive signals on queues and threads of its own, outside the worker. -->
  <node pkg="imav_common" type="nodelet_stack" name="imav_manager" output="screen" required="true">
    <!-- With the command latency the simulator renders on one core while the stack runs on the
         other: llvmpipe rasterises in the simulator's thread instead of contending with it. -->
    <env if="$(eval str(arg('command_latency_frames')) == '1')" name="LP_NUM_THREADS" value="0"/>
    <param name="num_worker_threads" value="1"/>
    <rosparam param="nodelets">
      - {name: camera_mount_tf, type: imav_common/CameraMountTf}
      - {name: arena_markers, type: imav_common/ArenaMarkers}
      - {name: detector, type: imav_detector/Detector}
      - {name: pnp, type: imav_pnp/Pnp}
      - {name: ekf, type: imav_ekf/Ekf}
      - {name: mission, type: imav_mission/Mission}
      - {name: simulator, type: imav_sim/Simulator}
      - {name: monitor, type: imav_common/ProcessMonitor}
    </rosparam>
  </node>

  <!-- The nodelets' private parameters, /<name>/..., where `nodelet load` would have put them. -->
  <group ns="camera_mount_tf">
    <param name="camera_mount_file" value="$(find imav_common)/config/front_camera_mount.yaml"/>
  </group>

  <group ns="arena_markers">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
  </group>

  <!-- imav_sim's pixels are 255 x linear radiance: no tone curve to undo (config/detector.yaml). -->
  <group ns="detector">
    <param name="gamma" value="1.0"/>
  </group>

  <group ns="pnp">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
    <rosparam param="methods" subst_value="true">$(arg pnp_methods)</rosparam>
  </group>

  <group ns="ekf">
    <rosparam file="$(find imav_ekf)/config/$(arg sensor_profile).yaml"/>
    <param name="pnp_method" value="$(arg pnp_method)"/>
  </group>

  <group ns="mission">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
    <param name="mission_file" value="$(arg mission_file)"/>
    <param name="result_file" value="$(arg result)"/>
    <param name="pose_source" value="$(arg pose_source)"/>
    <param name="entry" value="$(arg entry)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="exit_when_done" value="$(arg exit_when_done)"/>
    <!-- The drone's command limits: the SDK's indoor defaults, as the simulator uses them. -->
    <param name="max_tilt_deg" value="12.0"/>
    <param name="max_vz" value="0.7"/>
    <param name="max_yaw_rate_deg" value="100.0"/>
  </group>

  <!-- The simulator starts stepping once the mission subscribes to sim/tick, which the mission
       does when the pipeline's nodelets are ready, whatever order the manager loads them in (and,
       with record:=true, once the recorder does too). -->
  <group ns="simulator">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
    <param name="camera_info_file" value="$(find imav_common)/config/ardrone_front.yaml"/>
    <param name="camera_mount_file" value="$(find imav_common)/config/front_camera_mount.yaml"/>
    <param name="sensor_profile" value="$(arg sensor_profile)"/>
    <param if="$(eval arg('lens') != '')" name="lens" value="$(arg lens)"/>
    <param name="seed" value="$(arg seed)"/>
    <param name="start_x" value="$(arg start_x)"/>
    <param name="start_y" value="$(arg start_y)"/>
    <param name="start_yaw_deg" value="$(arg start_yaw)"/>
    <param name="ambient" value="$(arg ambient)"/>
    <param name="sun" value="$(arg sun)"/>
    <param name="exposure" value="$(arg exposure)"/>
    <param name="image_noise_sigma" value="$(arg image_noise)"/>
    <param name="camera_cut_time" value="$(arg camera_cut_time)"/>
    <param name="lockstep" value="$(arg lockstep)"/>
    <param name="real_time_factor" value="$(arg real_time_factor)"/>
    <param name="command_latency_frames" value="$(arg command_latency_frames)"/>
    <!-- The mission, and the recorder when there is one. -->
    <param name="tick_subscribers" value="$(eval 2 if arg('record') else 1)"/>
    <group if="$(arg realtime_navdata)">
      <param name="imu_rate" value="200.0"/>
      <param name="navdata_rate" value="200.0"/>
    </group>
    <!-- Faults and single effects, after the profile's parameters so that they win. -->
    <rosparam if="$(eval arg('faults') != '')" command="load"
              file="$(eval arg('faults') if arg('faults').endswith('.yaml') else find('imav_sim') + '/config/faults/' + arg('faults') + '.yaml')"/>
    <rosparam subst_value="true">$(arg sim_params)</rosparam>
  </group>

  <!-- rosbag record subscribes to topics given by name at once, before the sim clock runs (given
       as regular expressions, -e, it would only look for them once /clock is past zero, seconds
       into the flight). The simulator waits for it as its second listener on sim/tick (given
       last, so its other subscriptions were made before), so the bag holds the flight from its
       first period; a link that the master announces late can still start later (seen once: the
       mission's state 7 s into the flight). It listens over TCP and never affects the flight. -->
  <group if="$(arg record)">
    <node if="$(arg record_images)" pkg="rosbag" type="record" name="record"
          args="-O $(arg bag) /ardrone/front/image_raw $(arg record_topics) /sim/tick"/>
    <node unless="$(arg record_images)" pkg="rosbag" type="record" name="record" args="-O $(arg bag) $(arg record_topics) /sim/tick"/>
  </group>

  <include unless="$(arg headless)" file="$(find imav_launch)/rviz.launch"/>
</launch>
