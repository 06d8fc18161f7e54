// imav_detector/Detector: door and window frames in the front camera's images.
//
// Subscribes ardrone/front/image_raw and ardrone/front/camera_info (its K and D: the distortion is
// real); publishes imav_msgs/LandmarkDetections on detector/landmarks for every image, stamped with
// the image's header, and detector/debug_image (rgb8, detections drawn) only while it has subscribers.
// An image that cannot be used (no camera_info yet, a bad camera_info, an empty or malformed image,
// an unsupported encoding, a size that disagrees with camera_info) still gets its message, with no
// landmarks, and a throttled warning saying why (and, but for a missing camera_info, a report on
// modules/errors): consumers keep the per-frame contract while the module runs.
// A module (imav_common/ros/module.h): stopped, it drops images; ~reset forgets the camera_info and
// rereads the options.
// Parameters (private, reread on reset): the DetectorOptions fields by name (detector_options.h).
#include <cv_bridge/cv_bridge.h>
#include <imav_msgs/LandmarkDetections.h>
#include <nodelet/nodelet.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <atomic>
#include <boost/make_shared.hpp>
#include <chrono>
#include <memory>
#include <pluginlib/class_list_macros.hpp>
#include <sstream>

#include "imav_common/names.h"
#include "imav_common/ros/landmark_conversion.h"
#include "imav_common/ros/module.h"
#include "imav_detector/camera_info_conversion.h"
#include "imav_detector/debug_drawing.h"
#include "imav_detector/image_conversion.h"
#include "imav_detector/landmark_detector.h"

namespace imav::detector {

class DetectorNodelet : public Module {
  bool Setup(std::string*) override {
    ros::NodeHandle& nh = getNodeHandle();
    const ros::SubscriberStatusCallback connection = [this](const ros::SingleSubscriberPublisher&) {
      debug_wanted_ = debug_pub_.getNumSubscribers() > 0;
    };
    debug_pub_ = nh.advertise<sensor_msgs::Image>(topics::kDetectorDebugImage, 1, connection, connection);
    info_sub_ = nh.subscribe(topics::kFrontCameraInfo, 5, &DetectorNodelet::OnCameraInfo, this);
    image_sub_ = nh.subscribe(topics::kFrontImage, 5, &DetectorNodelet::OnImage, this);
    // The output last: the master listing it tells the lockstep mission that this stage is
    // subscribed to its inputs (docs/architecture.md, Lockstep).
    landmarks_pub_ = nh.advertise<imav_msgs::LandmarkDetections>(topics::kLandmarks, 10);
    return true;
  }

  bool Configure(std::string* error) override {
    options_ = DetectorOptions{};
    if (!ReadOptions(getPrivateNodeHandle(), &options_, error)) return false;
    info_.reset();
    used_info_.reset();
    info_error_.clear();
    detector_.reset();
    return true;
  }

  bool ReadOptions(const ros::NodeHandle& pnh, DetectorOptions* o, std::string* error) {
    std::ostringstream resolved;
    auto get = [&](const char* name, auto* value) {
      pnh.param(name, *value, *value);
      resolved << " " << name << "=" << *value;
    };
    VisitOptions(o, get);
    const std::string bad = o->Validate();
    if (!bad.empty()) {
      *error = "bad detector parameters: " + bad;
      return false;
    }
    NODELET_INFO("detector options:%s", resolved.str().c_str());
    return true;
  }

  void OnCameraInfo(const sensor_msgs::CameraInfoConstPtr& info) {
    auto lock = Lock();
    if (!Accepting(info->header.stamp)) return;
    info_ = info;
  }

  // The detector for the latest camera_info, rebuilt only when the camera changes.
  bool CurrentDetector(std::string* error) {
    if (!info_) {
      *error = std::string("no camera_info received yet on ") + info_sub_.getTopic();
      return false;
    }
    if (info_ != used_info_) {
      used_info_ = info_;
      info_error_.clear();
      CameraModel camera;
      if (!CameraModelFromInfo(*info_, &camera, &info_error_)) {
        detector_.reset();
      } else if (!detector_ || !SameCamera(detector_->camera(), camera)) {
        try {
          detector_ = std::make_unique<LandmarkDetector>(options_, camera);
          NODELET_INFO("camera %dx%d fx %.2f fy %.2f cx %.2f cy %.2f D [%.4f %.4f %.4f %.4f %.4f]", camera.width,
                       camera.height, camera.K(0, 0), camera.K(1, 1), camera.K(0, 2), camera.K(1, 2), camera.D[0],
                       camera.D[1], camera.D[2], camera.D[3], camera.D[4]);
        } catch (const std::invalid_argument& e) {
          detector_.reset();
          info_error_ = e.what();
        }
      }
    }
    if (!detector_) *error = info_error_;
    return detector_ != nullptr;
  }

  static bool SameCamera(const CameraModel& a, const CameraModel& b) {
    return a.width == b.width && a.height == b.height && a.K == b.K && a.D == b.D;
  }

  // The image as rgb8, or false with the reason. Checks the buffer before cv_bridge reads it.
  bool ImageAsRgb(const sensor_msgs::ImageConstPtr& msg, cv::Mat* rgb, std::string* error) {
    namespace enc = sensor_msgs::image_encodings;
    if (msg->width == 0 || msg->height == 0) {
      *error = "empty image (" + std::to_string(msg->width) + "x" + std::to_string(msg->height) + ")";
      return false;
    }
    int bytes_per_pixel = 0;
    try {
      bytes_per_pixel = enc::numChannels(msg->encoding) * enc::bitDepth(msg->encoding) / 8;
    } catch (const std::exception&) {
      *error = "unknown encoding '" + msg->encoding + "'";
      return false;
    }
    if (msg->step < msg->width * static_cast<uint32_t>(bytes_per_pixel) ||
        msg->data.size() < static_cast<size_t>(msg->step) * msg->height) {
      *error = "malformed image: step " + std::to_string(msg->step) + " and " + std::to_string(msg->data.size()) +
               " bytes do not hold " + std::to_string(msg->width) + "x" + std::to_string(msg->height) + " " +
               msg->encoding;
      return false;
    }
    if (msg->is_bigendian && enc::bitDepth(msg->encoding) > 8) {
      *error = "big-endian " + msg->encoding + " images are not supported";
      return false;
    }
    cv_bridge::CvImageConstPtr view;
    try {
      view = cv_bridge::toCvShare(msg);  // a view of the message's pixels, no copy
    } catch (const std::exception& e) {
      *error = std::string("cv_bridge: ") + e.what();
      return false;
    }
    return ToRgb8(view->image, msg->encoding, &conversion_, rgb, error);
  }

  void OnImage(const sensor_msgs::ImageConstPtr& msg) {
    auto lock = Lock();
    if (!TakeInput(msg->header.stamp)) return;
    const auto start = std::chrono::steady_clock::now();
    auto out = boost::make_shared<imav_msgs::LandmarkDetections>();
    out->header = msg->header;
    out->image_width = msg->width;
    out->image_height = msg->height;
    std::string error;
    cv::Mat rgb;
    detections_.clear();
    // Camera and image problems are throttled apart, so one cannot hide the other.
    if (!CurrentDetector(&error)) {
      NODELET_WARN_THROTTLE(5.0, "image at %.3f not used (published with no landmarks): %s",
                            msg->header.stamp.toSec(), error.c_str());
      if (info_) Rejected(msg->header.stamp, "bad_camera_info", error);
    } else if (!ImageAsRgb(msg, &rgb, &error) || !detector_->Detect(rgb, &detections_, &error)) {
      NODELET_WARN_THROTTLE(5.0, "bad image at %.3f (published with no landmarks): %s", msg->header.stamp.toSec(),
                            error.c_str());
      Rejected(msg->header.stamp, "bad_image", error);
    }
    const bool ok = error.empty();
    for (const FrameDetection& d : detections_) {
      out->landmarks.push_back(
          ToLandmarkMsg(d.id, d.score, d.corners_raw, d.corners_undistorted, d.sigma_px, d.corner_valid));
    }
    out->processing_time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    landmarks_pub_.publish(out);
    Produced(msg->header.stamp);
    if (ok && debug_wanted_) PublishDebug(*msg, rgb);
  }

  void PublishDebug(const sensor_msgs::Image& source, const cv::Mat& rgb) {
    auto debug = boost::make_shared<sensor_msgs::Image>();
    debug->header = source.header;
    debug->width = rgb.cols;
    debug->height = rgb.rows;
    debug->encoding = sensor_msgs::image_encodings::RGB8;
    debug->step = 3 * rgb.cols;
    debug->data.resize(static_cast<size_t>(debug->step) * rgb.rows);
    cv::Mat canvas(rgb.rows, rgb.cols, CV_8UC3, debug->data.data(), debug->step);
    rgb.copyTo(canvas);
    DrawDetections(detections_, &canvas);
    debug_pub_.publish(debug);
  }

  DetectorOptions options_;
  ros::Publisher landmarks_pub_, debug_pub_;
  ros::Subscriber info_sub_, image_sub_;
  std::atomic<bool> debug_wanted_{false};
  sensor_msgs::CameraInfoConstPtr info_, used_info_;
  std::string info_error_;
  std::unique_ptr<LandmarkDetector> detector_;
  ConversionBuffer conversion_;
  std::vector<FrameDetection> detections_;
};

}  // namespace imav::detector

PLUGINLIB_EXPORT_CLASS(imav::detector::DetectorNodelet, nodelet::Nodelet)
