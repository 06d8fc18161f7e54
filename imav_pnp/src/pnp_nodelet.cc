// imav_pnp/Pnp: every configured PnP method on the same detections, one PnpFrame per message.
//
// Subscribes: detector/landmarks (imav_msgs/LandmarkDetections), ardrone/front/camera_info.
// Publishes:  pnp/frame (imav_msgs/PnpFrame, for every detections message, stamped with it) and,
//             per method M that succeeded, pnp/M/pose (base_link in world) and pnp/M/camera_pose
//             (front_camera_optical in world), geometry_msgs/PoseWithCovarianceStamped, frame world.
// Parameters (imav::ParamReader): ~arena_file (required), ~methods (list; default every method),
//             ~max_reproj_rms_px (default 10); the arena and the threshold are reread on reset.
// A module (imav_common/ros/module.h): stopped, it drops its inputs; ~reset forgets the camera_info
// (the camera mount, static, stays).
// The mount base_link -> front_camera_optical comes from static tf (/tf_static, read on this
// nodelet's own queue: the latched mount is queued the moment the subscription is made, long before
// the simulator's first image, so every frame is solved with it). A frame before the mount is
// answered with estimates that say so, and a warning comes every few seconds. Every subscription
// and advertisement is made in the set-up, on the loading thread: roscpp links a subscriber to a
// publisher of the same process twice when both are made at once on two threads. pnp/frame is
// advertised last: the master listing it tells the lockstep mission that this stage is subscribed
// to its inputs (docs/architecture.md, Lockstep). Covariances: world_pose.h (x, y, z, then a
// rotation vector about the fixed world axes).
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/PnpFrame.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include <Eigen/Geometry>
#include <boost/make_shared.hpp>
#include <memory>
#include <pluginlib/class_list_macros.hpp>

#include "imav_common/arena.h"
#include "imav_common/names.h"
#include "imav_common/ros/module.h"
#include "imav_common/ros/param_reader.h"
#include "imav_pnp/detections_to_problem.h"
#include "imav_pnp/pnp.h"
#include "imav_pnp/world_pose.h"

namespace imav::pnp {
namespace {

geometry_msgs::Pose ToPoseMsg(const Eigen::Matrix3d& R, const Eigen::Vector3d& p) {
  geometry_msgs::Pose m;
  const Eigen::Quaterniond q(R);
  m.position.x = p.x();
  m.position.y = p.y();
  m.position.z = p.z();
  m.orientation.w = q.w();
  m.orientation.x = q.x();
  m.orientation.y = q.y();
  m.orientation.z = q.z();
  return m;
}

geometry_msgs::PoseWithCovariance ToPoseWithCovariance(const WorldPose& w) {
  geometry_msgs::PoseWithCovariance m;
  m.pose = ToPoseMsg(w.R_world_body, w.p_world_body);
  for (int i = 0; i < 6; ++i) {
    for (int j = 0; j < 6; ++j) m.covariance[6 * i + j] = w.covariance(i, j);
  }
  return m;
}

Eigen::Isometry3d ToIsometry(const geometry_msgs::Transform& t) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::Quaterniond(t.rotation.w, t.rotation.x, t.rotation.y, t.rotation.z).normalized().toRotationMatrix();
  T.translation() << t.translation.x, t.translation.y, t.translation.z;
  return T;
}

}  // namespace

class PnpNodelet : public Module {
  struct MethodOutput {
    Method method;
    ros::Publisher pose, camera_pose;
  };

  bool Setup(std::string* error) override {
    ros::NodeHandle& nh = getNodeHandle();
    ParamReader params(getPrivateNodeHandle(), BaseParameters());
    std::vector<std::string> names;
    for (Method m : AllMethods()) names.push_back(MethodName(m));
    params.Get("methods", &names);
    setup_parameters_ = params.Read();  // Configure reads the rest and judges the unread ones
    NODELET_INFO("%s set-up parameters: %s", getName().c_str(), params.Summary().c_str());
    if (!params.error().empty()) return *error = params.error() + "e.g. [refined, rpnp]", false;
    if (names.empty()) return *error = "~methods is empty: name at least one PnP method", false;
    for (const std::string& name : names) {
      Method m;
      if (!ParseMethod(name, &m)) {
        std::string known;
        for (Method k : AllMethods()) known += " " + MethodName(k);
        return *error = "~methods: unknown method '" + name + "' (known:" + known + ")", false;
      }
      const std::string prefix = std::string(topics::kPnpPosePrefix) + name;
      outputs_.push_back({m, nh.advertise<geometry_msgs::PoseWithCovarianceStamped>(prefix + "/pose", 10),
                          nh.advertise<geometry_msgs::PoseWithCovarianceStamped>(prefix + "/camera_pose", 10)});
      methods_ += " " + name;
    }
    camera_info_sub_ = nh.subscribe(topics::kFrontCameraInfo, 1, &PnpNodelet::OnCameraInfo, this);
    mount_wait_timer_ = nh.createWallTimer(ros::WallDuration(5.0), [this](const ros::WallTimerEvent&) {
      auto lock = Lock();
      if (!have_mount_) {
        NODELET_WARN("pnp: still no camera mount %s -> %s on %s: not solving", frames::kBase,
                     frames::kFrontCameraOptical, kTfStatic);
      }
    });
    tf_static_sub_ = nh.subscribe(kTfStatic, 10, &PnpNodelet::OnTfStatic, this);
    detections_sub_ = nh.subscribe(topics::kLandmarks, 10, &PnpNodelet::OnDetections, this);
    frame_pub_ = nh.advertise<imav_msgs::PnpFrame>(topics::kPnpFrame, 10);
    return true;
  }

  bool Configure(std::string* error) override {
    ParamReader params(getPrivateNodeHandle(), setup_parameters_);
    std::string arena_file;
    options_ = PnpOptions{};
    params.Require("arena_file", &arena_file);
    params.Get("max_reproj_rms_px", &options_.max_reproj_rms_px);
    if (!(*error = params.Finish(getName())).empty()) {
      if (arena_file.empty()) *error += "~arena_file must name the arena YAML (imav_common/config/arena.yaml)";
      return false;
    }
    try {
      arena_ = LoadArena(arena_file);
    } catch (const ArenaError& e) {
      return *error = e.what(), false;
    }
    if (!(options_.max_reproj_rms_px > 0.0)) {
      return *error = "~max_reproj_rms_px must be positive, got " + std::to_string(options_.max_reproj_rms_px), false;
    }
    have_camera_ = false;
    camera_problem_.clear();
    K_ = Eigen::Matrix3d::Identity();
    dist_ = {};
    NODELET_INFO("pnp: arena %s, methods:%s, max_reproj_rms_px %g, corners_raw with the camera_info distortion%s",
                 arena_file.c_str(), methods_.c_str(), options_.max_reproj_rms_px,
                 have_mount_ ? "" : "; waiting for the camera mount on /tf_static");
    return true;
  }

  // Static transforms go into the buffer until the mount can be looked up; then the nodelet starts.
  void OnTfStatic(const tf2_msgs::TFMessage::ConstPtr& msg) {
    auto lock = Lock();
    if (have_mount_) return;
    for (const geometry_msgs::TransformStamped& t : msg->transforms) {
      try {
        tf_buffer_.setTransform(t, "tf_static", true);
      } catch (const tf2::TransformException& e) {
        NODELET_WARN_THROTTLE(5.0, "pnp: ignoring a static transform: %s", e.what());
      }
    }
    if (!tf_buffer_.canTransform(frames::kBase, frames::kFrontCameraOptical, ros::Time(0))) return;
    try {
      body_to_camera_ = ToIsometry(
          tf_buffer_.lookupTransform(frames::kBase, frames::kFrontCameraOptical, ros::Time(0)).transform);
    } catch (const tf2::TransformException& e) {
      NODELET_WARN_THROTTLE(5.0, "pnp: %s", e.what());
      return;
    }
    have_mount_ = true;
    const Eigen::Vector3d p = body_to_camera_.translation();
    NODELET_INFO("pnp: camera mount %s -> %s at (%.3f, %.3f, %.3f) m: solving", frames::kBase,
                 frames::kFrontCameraOptical, p.x(), p.y(), p.z());
  }

  void OnCameraInfo(const sensor_msgs::CameraInfo::ConstPtr& info) {
    auto lock = Lock();
    if (!Accepting(info->header.stamp)) return;
    camera_problem_ = "";
    const bool plumb_bob = info->distortion_model == "plumb_bob" || (info->distortion_model.empty() && info->D.empty());
    if (!plumb_bob || info->D.size() > 5) {
      camera_problem_ = "camera_info: only plumb_bob with at most 5 coefficients is supported, got '" +
                        info->distortion_model + "' with " + std::to_string(info->D.size());
    } else if (!(info->K[0] > 0.0) || !(info->K[4] > 0.0)) {
      camera_problem_ = "camera_info: K has no positive focal lengths (uncalibrated camera)";
    }
    if (!camera_problem_.empty()) {
      NODELET_WARN_THROTTLE(5.0, "%s", camera_problem_.c_str());
      Rejected(info->header.stamp, "bad_camera_info", camera_problem_);
      have_camera_ = false;  // never solve with a camera the latest camera_info contradicts
      return;
    }
    K_ = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(info->K.data());
    dist_ = {};
    for (size_t k = 0; k < info->D.size(); ++k) dist_[k] = info->D[k];
    have_camera_ = true;
  }

  void OnDetections(const imav_msgs::LandmarkDetections::ConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    auto frame = boost::make_shared<imav_msgs::PnpFrame>();
    frame->header.stamp = msg->header.stamp;
    frame->header.frame_id = frames::kWorld;
    if (!msg->header.frame_id.empty() && msg->header.frame_id != frames::kFrontCameraOptical) {
      NODELET_WARN_THROTTLE(5.0, "pnp: detections in frame '%s', expected '%s'; using the mount of the latter",
                            msg->header.frame_id.c_str(), frames::kFrontCameraOptical);
    }
    const DetectionPoints points = CollectPoints(*msg, arena_);
    for (const std::string& s : points.skipped) NODELET_WARN_THROTTLE(5.0, "pnp: skipped %s", s.c_str());
    std::string common_failure;
    PnpProblem problem;
    // With no points the camera does not matter (and the first image's detections may come before
    // or after the first camera_info: the frame must say the same either way).
    if (!have_mount_ && !points.object_points.empty()) {
      common_failure = std::string("no camera mount ") + frames::kBase + " -> " + frames::kFrontCameraOptical +
                       " on " + kTfStatic + " yet";
    } else if (!have_camera_ && !points.object_points.empty()) {
      common_failure = camera_problem_.empty() ? std::string("no camera_info on ") + topics::kFrontCameraInfo + " yet"
                                               : camera_problem_;
    }
    problem.K = K_;
    problem.dist = dist_;
    problem.object_points = points.object_points;
    problem.image_points = points.image_points;
    problem.sigma_px = points.sigma_px;
    for (const MethodOutput& out : outputs_) {
      imav_msgs::PnpEstimate est;
      est.method = MethodName(out.method);
      est.num_points = static_cast<uint32_t>(problem.object_points.size());
      if (!common_failure.empty()) {
        est.ok = false;
        est.status = common_failure;
        frame->estimates.push_back(est);
        continue;
      }
      const PnpResult r = SolvePnp(out.method, problem, options_);
      est.ok = r.ok;
      est.status = r.status;
      est.reproj_rms_px = r.reproj_rms_px;
      est.time_us = r.time_us;
      if (r.ok) {
        est.world_in_camera = ToPoseMsg(r.R, r.t);
        est.range_m = r.range_m;
        est.base_in_world = ToPoseWithCovariance(BodyInWorld(r.R, r.t, r.covariance, body_to_camera_));
        Publish(out.pose, msg->header.stamp, est.base_in_world);
        Publish(out.camera_pose, msg->header.stamp,
                ToPoseWithCovariance(BodyInWorld(r.R, r.t, r.covariance, Eigen::Isometry3d::Identity())));
      } else {
        NODELET_WARN_THROTTLE(5.0, "pnp: %s: %s", est.method.c_str(), est.status.c_str());
      }
      frame->estimates.push_back(est);
    }
    frame_pub_.publish(frame);
    Produced(msg->header.stamp);
  }

  static void Publish(const ros::Publisher& pub, const ros::Time& stamp, const geometry_msgs::PoseWithCovariance& pose) {
    auto m = boost::make_shared<geometry_msgs::PoseWithCovarianceStamped>();
    m->header.stamp = stamp;
    m->header.frame_id = frames::kWorld;
    m->pose = pose;
    pub.publish(m);
  }

  Arena arena_;
  PnpOptions options_;
  std::vector<MethodOutput> outputs_;
  std::string methods_;
  std::vector<std::string> setup_parameters_;
  static constexpr const char* kTfStatic = "/tf_static";  // tf2's topic of static transforms
  tf2::BufferCore tf_buffer_;
  ros::Publisher frame_pub_;
  ros::Subscriber camera_info_sub_, detections_sub_, tf_static_sub_;
  ros::WallTimer mount_wait_timer_;
  bool have_camera_ = false;
  std::string camera_problem_;
  Eigen::Matrix3d K_ = Eigen::Matrix3d::Identity();
  std::array<double, 5> dist_{};
  bool have_mount_ = false;
  Eigen::Isometry3d body_to_camera_ = Eigen::Isometry3d::Identity();
};

}  // namespace imav::pnp

PLUGINLIB_EXPORT_CLASS(imav::pnp::PnpNodelet, nodelet::Nodelet)
