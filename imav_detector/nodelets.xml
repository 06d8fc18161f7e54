<library path="lib/libimav_detector_nodelets">
  <class name="imav_detector/Detector" type="imav::detector::DetectorNodelet" base_class_type="nodelet::Nodelet">
    <description>Door and window frames in the front camera's images: detector/landmarks for every image, detector/debug_image while watched.</description>
  </class>
</library>
