// sensor_msgs/CameraInfo to the camera model the detector uses (nodelet glue).
#pragma once

#include <sensor_msgs/CameraInfo.h>

#include <string>

#include "imav_common/camera_model.h"

namespace imav::detector {

// False with the reason when the message is unusable: zero size, non-positive or non-finite
// focal lengths, a distortion model other than plumb_bob (or none with no coefficients).
bool CameraModelFromInfo(const sensor_msgs::CameraInfo& info, CameraModel* camera, std::string* error);

}  // namespace imav::detector
