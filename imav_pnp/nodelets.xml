<library path="lib/libimav_pnp_nodelets">
  <class name="imav_pnp/Pnp" type="imav::pnp::PnpNodelet" base_class_type="nodelet::Nodelet">
    <description>Runs the configured PnP methods side by side on every detections message; publishes pnp/frame and, per method, the drone's and the camera's pose in the world.</description>
  </class>
</library>
