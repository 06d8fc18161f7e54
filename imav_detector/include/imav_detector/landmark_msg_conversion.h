// A detection to its message (nodelet glue).
#pragma once

#include <imav_msgs/Landmark.h>

#include "imav_detector/frame_detection.h"

namespace imav::detector {

imav_msgs::Landmark ToLandmarkMsg(const FrameDetection& d);

}  // namespace imav::detector
