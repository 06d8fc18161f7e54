#include "imav_calibrate/bag_frames.h"

#include <imav_msgs/LandmarkDetections.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>

#include "imav_common/names.h"

namespace imav::calibrate {
namespace {

struct Attitude {
  double roll, pitch, sigma;
};

}  // namespace

BagFrames ReadBagFrames(const std::string& path, const Arena& arena, const BagOptions& o) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    throw std::runtime_error(path + ": not a readable bag (" + e.what() + ")");
  }
  const std::string landmarks = o.topic_prefix + topics::kLandmarks;
  const std::string odom = o.topic_prefix + topics::kEkfOdom;

  std::map<double, Attitude> attitudes;  // by stamp
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(odom))) {
    const auto msg = m.instantiate<nav_msgs::Odometry>();
    if (!msg) continue;
    const auto& q = msg->pose.pose.orientation;
    const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
    if (!std::isfinite(quat.norm()) || quat.norm() < 0.5) continue;
    const Eigen::Vector3d a = BodyAngles(quat.normalized().toRotationMatrix());
    const double var = std::max(msg->pose.covariance[21], msg->pose.covariance[28]);  // roll, pitch (world axes)
    const double sigma = std::max(o.min_attitude_sigma, std::isfinite(var) && var > 0 ? std::sqrt(var) : 0.0);
    attitudes[msg->header.stamp.toSec()] = {a[0], a[1], sigma};
  }
  if (attitudes.empty()) throw std::runtime_error(path + ": no " + odom + " (nav_msgs/Odometry): the attitude priors come from it");

  BagFrames out;
  int index = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(landmarks))) {
    const auto msg = m.instantiate<imav_msgs::LandmarkDetections>();
    if (!msg) continue;
    ++out.images;
    if (index++ % o.every != 0) continue;
    const double t = msg->header.stamp.toSec() - o.image_delay;
    auto it = attitudes.lower_bound(t);
    const Attitude* best = nullptr;
    double gap = o.max_attitude_gap;
    if (it != attitudes.end() && it->first - t <= gap) {
      best = &it->second;
      gap = it->first - t;
    }
    if (it != attitudes.begin() && t - std::prev(it)->first <= gap) best = &std::prev(it)->second;
    if (!best) {
      ++out.without_attitude;
      continue;
    }
    CalibrationFrame f;
    f.stamp = t;
    f.roll = best->roll;
    f.pitch = best->pitch;
    f.attitude_sigma = best->sigma;
    for (const auto& lm : msg->landmarks) {
      const imav::Landmark* known = nullptr;
      for (const imav::Landmark* a : arena.Landmarks())
        if (a->id == lm.id) known = a;
      if (!known) {
        ++out.unknown_landmarks;
        continue;
      }
      for (int k = 0; k < 4; ++k) {
        if (!lm.corner_valid[k]) continue;
        f.corners.push_back({known->outer_corners[k], Eigen::Vector2d(lm.corners_raw[2 * k], lm.corners_raw[2 * k + 1]),
                             lm.sigma_px[k]});
      }
    }
    if (!f.corners.empty()) out.frames.push_back(std::move(f));
  }
  if (out.images == 0) throw std::runtime_error(path + ": no " + landmarks + " (imav_msgs/LandmarkDetections)");
  return out;
}

}  // namespace imav::calibrate
