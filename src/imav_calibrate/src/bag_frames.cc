#include "imav_calibrate/bag_frames.h"

#include <imav_msgs/LandmarkDetections.h>
#include <imav_msgs/Navdata.h>
#include <nav_msgs/Odometry.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/TimeReference.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "imav_common/names.h"

namespace imav::calibrate {
namespace {

struct Attitude {
  double roll, pitch, sigma;
};

// The sample nearest to t within max_gap, or null.
template <typename T>
const T* Nearest(const std::map<double, T>& samples, double t, double max_gap) {
  const T* best = nullptr;
  double gap = max_gap;
  const auto it = samples.lower_bound(t);
  if (it != samples.end() && it->first - t <= gap) {
    best = &it->second;
    gap = it->first - t;
  }
  if (it != samples.begin() && t - std::prev(it)->first <= gap) best = &std::prev(it)->second;
  return best;
}

struct BodyTruth {
  Eigen::Vector3d position;
  Eigen::Quaterniond orientation;
};

// The true body pose at t, the position interpolated between its neighbours (at most 50 ms
// apart), the orientation the nearer one's; false when the truth does not cover t.
bool TruthAt(const std::map<double, BodyTruth>& truth, double t, BodyTruth* out) {
  const auto next = truth.lower_bound(t);
  if (next == truth.end()) return false;
  if (next->first == t) {
    *out = next->second;
    return true;
  }
  if (next == truth.begin()) return false;
  const auto prev = std::prev(next);
  if (next->first - prev->first > 0.05) return false;
  const double w = (t - prev->first) / (next->first - prev->first);
  out->position = (1.0 - w) * prev->second.position + w * next->second.position;
  out->orientation = w < 0.5 ? prev->second.orientation : next->second.orientation;
  return true;
}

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
  std::map<double, Eigen::Vector3d> rates, velocities;  // body-frame gyro (rad/s), navdata velocity (m/s)
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(o.topic_prefix + topics::kImu))) {
    if (const auto imu = m.instantiate<sensor_msgs::Imu>()) {
      const Eigen::Vector3d w(imu->angular_velocity.x, imu->angular_velocity.y, imu->angular_velocity.z);
      if (w.allFinite()) rates[imu->header.stamp.toSec()] = w;
    }
  }
  const std::string attitude_topic = o.topic_prefix + (o.attitude_from_ekf ? topics::kEkfOdom : topics::kNavdata);
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(attitude_topic))) {
    if (const auto nav = m.instantiate<imav_msgs::Navdata>()) {
      constexpr double kRad = M_PI / 180.0;
      const Eigen::Vector3d v = 1e-3 * Eigen::Vector3d(nav->vx, nav->vy, nav->vz);  // mm/s
      if (v.allFinite()) velocities[nav->header.stamp.toSec()] = v;
      if (std::isfinite(nav->rotX) && std::isfinite(nav->rotY)) {
        attitudes[nav->header.stamp.toSec()] = {nav->rotX * kRad, nav->rotY * kRad, o.navdata_attitude_sigma};
      }
    } else if (const auto msg = m.instantiate<nav_msgs::Odometry>()) {
      const auto& q = msg->pose.pose.orientation;
      const Eigen::Quaterniond quat(q.w, q.x, q.y, q.z);
      if (!std::isfinite(quat.norm()) || quat.norm() < 0.5) continue;
      const Eigen::Vector3d a = BodyAngles(quat.normalized().toRotationMatrix());
      const double var = std::max(msg->pose.covariance[21], msg->pose.covariance[28]);  // roll, pitch (world axes)
      const double sigma = std::max(o.min_attitude_sigma, std::isfinite(var) && var > 0 ? std::sqrt(var) : 0.0);
      attitudes[msg->header.stamp.toSec()] = {a[0], a[1], sigma};
    }
  }
  if (attitudes.empty()) {
    throw std::runtime_error(path + ": no " + attitude_topic + " (" +
                             (o.attitude_from_ekf ? "nav_msgs/Odometry" : "imav_msgs/Navdata") +
                             "): the attitude priors come from it");
  }

  std::map<double, BodyTruth> truth;
  std::map<double, double> exposure;  // published image stamp -> the moment it shows
  std::map<double, std::map<std::string, imav_msgs::Landmark>> true_corners;  // by published stamp, id
  if (o.read_truth) {
    const std::vector<std::string> topics = {o.topic_prefix + topics::kGroundTruth,
                                             o.topic_prefix + topics::kGroundTruthImageTime,
                                             o.topic_prefix + topics::kGroundTruthCorners};
    for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(topics))) {
      if (const auto gt = m.instantiate<nav_msgs::Odometry>()) {
        const auto& p = gt->pose.pose;
        truth[gt->header.stamp.toSec()] = {Eigen::Vector3d(p.position.x, p.position.y, p.position.z),
                                           Eigen::Quaterniond(p.orientation.w, p.orientation.x, p.orientation.y,
                                                              p.orientation.z)};
      } else if (const auto tr = m.instantiate<sensor_msgs::TimeReference>()) {
        exposure[tr->header.stamp.toSec()] = tr->time_ref.toSec();
      } else if (const auto c = m.instantiate<imav_msgs::LandmarkDetections>()) {
        for (const auto& lm : c->landmarks) true_corners[c->header.stamp.toSec()][lm.id] = lm;
      }
    }
    if (truth.empty()) throw std::runtime_error(path + ": no " + topics[0] + ": the evaluation needs the ground truth");
  }

  BagFrames out;
  int index = 0;
  for (const rosbag::MessageInstance& m : rosbag::View(bag, rosbag::TopicQuery(landmarks))) {
    const auto msg = m.instantiate<imav_msgs::LandmarkDetections>();
    if (!msg) continue;
    ++out.images;
    if (index++ % o.every != 0) continue;
    const double t = msg->header.stamp.toSec() - o.image_delay;
    const Attitude* best = Nearest(attitudes, t, o.max_attitude_gap);
    if (!best) {
      ++out.without_attitude;
      continue;
    }
    CalibrationFrame f;
    f.stamp = t;
    f.roll = best->roll;
    f.pitch = best->pitch;
    f.attitude_sigma = best->sigma;
    if (const Eigen::Vector3d* w = Nearest(rates, t, o.max_attitude_gap)) f.angular_velocity = *w;
    if (const Eigen::Vector3d* v = Nearest(velocities, t, o.max_attitude_gap)) f.velocity = *v;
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
    if (f.corners.empty()) continue;
    if (o.read_truth) {
      const double stamp = msg->header.stamp.toSec();
      const auto e = exposure.find(stamp);
      BodyTruth body;
      Eigen::Vector3d camera = Eigen::Vector3d::Constant(std::numeric_limits<double>::quiet_NaN());
      if (TruthAt(truth, e != exposure.end() ? e->second : stamp, &body)) {
        camera = body.position + body.orientation.normalized() * o.camera_in_base;
      }
      out.camera_truth.push_back(camera);
      const auto tc = true_corners.find(stamp);
      for (const auto& lm : msg->landmarks) {
        if (tc == true_corners.end() || !tc->second.count(lm.id)) continue;
        const imav_msgs::Landmark& t = tc->second.at(lm.id);
        for (int k = 0; k < 4; ++k) {
          if (!lm.corner_valid[k] || !t.corner_valid[k]) continue;
          out.corner_errors.emplace_back(lm.corners_raw[2 * k] - t.corners_raw[2 * k],
                                         lm.corners_raw[2 * k + 1] - t.corners_raw[2 * k + 1]);
        }
      }
    }
    out.frames.push_back(std::move(f));
  }
  if (out.images == 0) throw std::runtime_error(path + ": no " + landmarks + " (imav_msgs/LandmarkDetections)");
  return out;
}

}  // namespace imav::calibrate
