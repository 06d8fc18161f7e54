<launch>
  <!-- Whole-process real-time factor of the simulator nodelet: free running as fast as possible,
       camera at 30 Hz, one subscriber (imav_sim_topic_probe, its own process) to every topic.
       roslaunch imav_sim sim_rtf.launch   (ends when the probe has seen sim_seconds) -->
  <arg name="sim_seconds" default="20"/>
  <arg name="render" default="true" doc="false: no images, the rest of the simulator alone"/>
  <param name="/use_sim_time" value="true"/>
  <node pkg="nodelet" type="nodelet" name="manager" args="manager" output="screen">
    <param name="num_worker_threads" value="1"/>
  </node>
  <node pkg="nodelet" type="nodelet" name="simulator" args="load imav_sim/Simulator manager" output="log">
    <param name="arena_file" value="$(find imav_common)/config/arena.yaml"/>
    <param name="camera_info_file" value="$(find imav_common)/config/ardrone_front.yaml"/>
    <param name="camera_mount_file" value="$(find imav_common)/config/front_camera_mount.yaml"/>
    <param name="lockstep" value="false"/>
    <param name="real_time_factor" value="0.0"/>
    <param name="render" value="$(arg render)"/>
  </node>
  <node pkg="imav_sim" type="imav_sim_topic_probe" name="probe" output="screen" required="true">
    <param name="sim_seconds" value="$(arg sim_seconds)"/>
  </node>
</launch>
