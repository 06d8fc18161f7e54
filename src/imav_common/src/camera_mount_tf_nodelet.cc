// Publishes the front camera's mount (param ~camera_mount_file) as static tf:
// base_link -> front_camera_link -> front_camera_optical. The same nodelet serves the simulated
// and a real drone, so the mount is stated once. A module (imav_common/ros/module.h): ~reset
// rereads the file and publishes it again.
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <tf2_ros/static_transform_broadcaster.h>

#include <memory>

#include "imav_common/camera_model.h"
#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_common/ros/param_reader.h"
#include "imav_common/tf_conversions.h"

namespace imav {

class CameraMountTfNodelet : public Module {
  bool Setup(std::string*) override {
    broadcaster_ = std::make_unique<tf2_ros::StaticTransformBroadcaster>();
    return true;
  }

  bool Configure(std::string* error) override {
    ParamReader params(getPrivateNodeHandle(), BaseParameters());
    std::string path;
    params.Require("camera_mount_file", &path);
    if (!(*error = params.Finish(getName())).empty()) {
      *error += "~camera_mount_file must name imav_common/config/front_camera_mount.yaml";
      return false;
    }
    CameraMount mount;
    try {
      mount = LoadCameraMount(path);
    } catch (const CameraError& e) {
      *error = e.what();
      return false;
    }
    geometry_msgs::TransformStamped link, optical;
    link.header.frame_id = frames::kBase;
    link.child_frame_id = frames::kFrontCamera;
    link.transform = ToTransformMsg(mount.base_to_camera_link);
    optical.header.frame_id = frames::kFrontCamera;
    optical.child_frame_id = frames::kFrontCameraOptical;
    optical.transform = ToTransformMsg(mount.camera_link_to_optical);
    broadcaster_->sendTransform({link, optical});
    Produced(ros::Time::now());
    NODELET_INFO("camera mount from %s: %s -> %s -> %s", path.c_str(), frames::kBase, frames::kFrontCamera,
                 frames::kFrontCameraOptical);
    return true;
  }

  std::unique_ptr<tf2_ros::StaticTransformBroadcaster> broadcaster_;
};

}  // namespace imav

PLUGINLIB_EXPORT_CLASS(imav::CameraMountTfNodelet, nodelet::Nodelet)
