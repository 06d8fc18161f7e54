<class_libraries>
<library path="lib/libimav_sim_nodelets">
  <class name="imav_sim/Simulator" type="imav::sim::SimulatorNodelet" base_class_type="nodelet::Nodelet">
    <description>The simulated AR.Drone 2.0: ODE physics, on-board controller, IMU, sonar, navdata, OSMesa front camera, ground truth, /clock and lockstep.</description>
  </class>
</library>
<library path="lib/libimav_sim_probe_nodelet">
  <class name="imav_sim/TopicProbe" type="imav::sim::TopicProbeNodelet" base_class_type="nodelet::Nodelet">
    <description>Benchmark only: subscribes to every simulator topic and prints the real-time factor after sim_seconds.</description>
  </class>
</library>
</class_libraries>
