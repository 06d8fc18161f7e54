<launch>
  <!-- Whole-process real-time factor of the simulator nodelet: free running as fast as possible,
       camera at 30 Hz, one subscriber (the imav_sim/TopicProbe nodelet) to every topic.
         roslaunch imav_sim sim_rtf.launch            (ends when the probe has seen sim_seconds)
       in_process:=true (default) loads the probe into the simulator's manager, zero-copy as the
       stack's own nodelets; false runs it standalone, so every message is serialised to it as to
       rosbag or rviz. one_core:=true (default) pins the manager to CPU 0 and has llvmpipe draw in
       the simulator's thread. -->
  <arg name="sim_seconds" default="20"/>
  <arg name="render" default="true" doc="false: no images, the rest of the simulator alone"/>
  <arg name="in_process" default="true"/>
  <arg name="one_core" default="true"/>
  <param name="/use_sim_time" value="true"/>
  <env if="$(arg one_core)" name="LP_NUM_THREADS" value="0"/>
  <node pkg="imav_common" type="nodelet_stack" name="manager" output="screen" required="true"
        launch-prefix="$(eval 'taskset -c 0' if one_core else '')">
    <param name="num_worker_threads" value="1"/>
    <rosparam if="$(arg in_process)" param="nodelets">
      [{name: simulator, type: imav_sim/Simulator}, {name: probe, type: imav_sim/TopicProbe}]</rosparam>
    <rosparam unless="$(arg in_process)" param="nodelets">[{name: simulator, type: imav_sim/Simulator}]</rosparam>
  </node>
  <group ns="simulator">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
    <param name="camera_info_file" value="$(find imav_common)/config/ardrone_front.yaml"/>
    <param name="camera_mount_file" value="$(find imav_common)/config/front_camera_mount.yaml"/>
    <param name="lockstep" value="false"/>
    <param name="real_time_factor" value="0.0"/>
    <param name="render" value="$(arg render)"/>
  </group>
  <param name="probe/sim_seconds" value="$(arg sim_seconds)"/>
  <node unless="$(arg in_process)" pkg="nodelet" type="nodelet" name="probe" args="standalone imav_sim/TopicProbe"
        output="screen" required="true"/>
</launch>
