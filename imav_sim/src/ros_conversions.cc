#include "ros_conversions.h"

#include <ros/time.h>

#include <boost/make_shared.hpp>

#include "imav_common/names.h"
#include "imav_common/ros/landmark_conversion.h"
#include "imav_common/tf_conversions.h"

namespace imav::sim {
namespace {

geometry_msgs::Vector3 ToVector(const Eigen::Vector3d& v) {
  geometry_msgs::Vector3 m;
  m.x = v.x();
  m.y = v.y();
  m.z = v.z();
  return m;
}

geometry_msgs::Quaternion ToQuaternion(const Eigen::Quaterniond& q) {
  geometry_msgs::Quaternion m;
  m.w = q.w();
  m.x = q.x();
  m.y = q.y();
  m.z = q.z();
  return m;
}

void Diagonal(boost::array<double, 9>* cov, double sigma) {
  cov->fill(0.0);
  (*cov)[0] = (*cov)[4] = (*cov)[8] = sigma * sigma;
}

}  // namespace

uint8_t NavdataState(FlightState state) {
  switch (state) {
    case FlightState::kLanded: return imav_msgs::Navdata::LANDED;
    case FlightState::kTakingOff: return imav_msgs::Navdata::TAKING_OFF;
    case FlightState::kHovering: return imav_msgs::Navdata::HOVERING;
    case FlightState::kFlying: return imav_msgs::Navdata::FLYING;
    case FlightState::kLanding: return imav_msgs::Navdata::LANDING;
    case FlightState::kCrashed: return imav_msgs::Navdata::CRASHED;
  }
  return imav_msgs::Navdata::UNKNOWN;
}

VelocityCommand FromTwist(const geometry_msgs::Twist& t) {
  VelocityCommand c;
  c.linear_x = t.linear.x;
  c.linear_y = t.linear.y;
  c.linear_z = t.linear.z;
  c.angular_x = t.angular.x;
  c.angular_y = t.angular.y;
  c.angular_z = t.angular.z;
  return c;
}

sensor_msgs::ImuPtr ToImuMsg(const ImuSample& s, double orientation_sigma) {
  auto m = boost::make_shared<sensor_msgs::Imu>();
  m->header.stamp = ros::Time(s.stamp);
  m->header.frame_id = frames::kBase;
  m->orientation = ToQuaternion(s.orientation);
  m->angular_velocity = ToVector(s.angular_velocity);
  m->linear_acceleration = ToVector(s.linear_acceleration);
  Diagonal(&m->orientation_covariance, orientation_sigma);
  Diagonal(&m->angular_velocity_covariance, s.gyro_sigma);
  Diagonal(&m->linear_acceleration_covariance, s.accel_sigma);
  return m;
}

imav_msgs::NavdataPtr ToNavdataMsg(const NavdataSample& s) {
  constexpr double kDeg = 180.0 / M_PI, kG = 9.80665;
  auto m = boost::make_shared<imav_msgs::Navdata>();
  m->header.stamp = ros::Time(s.stamp);
  m->header.frame_id = frames::kBase;
  m->state = NavdataState(s.state);
  m->batteryPercent = s.battery_percent;
  m->rotX = s.rpy.x() * kDeg;
  m->rotY = s.rpy.y() * kDeg;
  m->rotZ = s.rpy.z() * kDeg;
  m->altd = static_cast<int32_t>(std::lround(s.altitude * 1000.0));
  m->vx = s.velocity_body.x() * 1000.0;
  m->vy = s.velocity_body.y() * 1000.0;
  m->vz = s.velocity_body.z() * 1000.0;
  m->ax = s.specific_force_body.x() / kG;
  m->ay = s.specific_force_body.y() / kG;
  m->az = s.specific_force_body.z() / kG;
  return m;
}

ardrone_autonomy::NavdataPtr ToDriverNavdataMsg(const NavdataSample& s) {
  const imav_msgs::NavdataPtr ours = ToNavdataMsg(s);
  auto m = boost::make_shared<ardrone_autonomy::Navdata>();
  m->header = ours->header;
  m->header.frame_id = "ardrone_base_link";
  m->state = ours->state == imav_msgs::Navdata::CRASHED ? uint32_t{imav_msgs::Navdata::UNKNOWN} : uint32_t{ours->state};
  m->batteryPercent = ours->batteryPercent;
  m->rotX = ours->rotX;
  m->rotY = ours->rotY;
  m->rotZ = ours->rotZ;
  m->altd = ours->altd;
  m->vx = ours->vx;
  m->vy = ours->vy;
  m->vz = ours->vz;
  m->ax = ours->ax;
  m->ay = ours->ay;
  m->az = ours->az;
  m->tm = static_cast<float>(s.stamp * 1e6);  // microseconds of the drone's own clock
  return m;
}

sensor_msgs::RangePtr ToRangeMsg(const SonarSample& s, const SonarParams& params) {
  auto m = boost::make_shared<sensor_msgs::Range>();
  m->header.stamp = ros::Time(s.stamp);
  m->header.frame_id = frames::kBase;
  m->radiation_type = sensor_msgs::Range::ULTRASOUND;
  m->field_of_view = params.field_of_view;
  m->min_range = params.min_range;
  m->max_range = params.max_range;
  m->range = s.range;
  return m;
}

nav_msgs::OdometryPtr ToOdometryMsg(const GroundTruthSample& s) {
  auto m = boost::make_shared<nav_msgs::Odometry>();
  m->header.stamp = ros::Time(s.stamp);
  m->header.frame_id = frames::kWorld;
  m->child_frame_id = frames::kBaseGroundTruth;
  m->pose.pose = ToPoseMsg(s.state.BaseInWorld());
  // Twist in the child frame, as nav_msgs/Odometry specifies.
  m->twist.twist.linear = ToVector(s.state.orientation.conjugate() * s.state.velocity);
  m->twist.twist.angular = ToVector(s.state.angular_velocity);
  return m;
}

geometry_msgs::TransformStamped ToTransformStamped(const GroundTruthSample& s) {
  geometry_msgs::TransformStamped t;
  t.header.stamp = ros::Time(s.stamp);
  t.header.frame_id = frames::kWorld;
  t.child_frame_id = frames::kBaseGroundTruth;
  t.transform = ToTransformMsg(s.state.BaseInWorld());
  return t;
}

imav_msgs::CollisionPtr ToCollisionMsg(const CollisionEvent& e) {
  auto m = boost::make_shared<imav_msgs::Collision>();
  m->header.stamp = ros::Time(e.stamp);
  m->header.frame_id = frames::kWorld;
  m->count = e.count;
  m->with = e.with;
  m->impact_speed = e.impact_speed;
  m->crashed = e.crashed;
  return m;
}

sensor_msgs::ImagePtr ToImageMsg(CameraFrame* frame, const CameraModel& camera, Corruption corruption) {
  auto m = boost::make_shared<sensor_msgs::Image>();
  m->header.stamp = ros::Time(frame->stamp);
  m->header.frame_id = frames::kFrontCameraOptical;
  m->width = camera.width;
  m->height = camera.height;
  m->encoding = "rgb8";
  m->is_bigendian = 0;
  m->step = camera.width * 3;
  m->data.swap(frame->rgb);
  switch (corruption) {
    case Corruption::kNone: break;
    case Corruption::kWrongSize:  // a header that disagrees with the camera (and with its own data)
      m->width = camera.width / 2;
      m->height = camera.height / 2;
      break;
    case Corruption::kWrongEncoding: m->encoding = "yuv9_mangled"; break;
    case Corruption::kTruncated: m->data.resize(m->data.size() / 3); break;
  }
  return m;
}

imav_msgs::LandmarkDetectionsPtr ToCornersMsg(const CameraFrame& frame, const CameraModel& camera) {
  auto m = boost::make_shared<imav_msgs::LandmarkDetections>();
  m->header.stamp = ros::Time(frame.stamp);
  m->header.frame_id = frames::kFrontCameraOptical;
  m->image_width = camera.width;
  m->image_height = camera.height;
  for (const LandmarkTruth& t : frame.corners) {
    // Score 1 and sigma 0: exact by construction.
    m->landmarks.push_back(ToLandmarkMsg(t.id, 1.0, t.raw, t.undistorted, {0.0, 0.0, 0.0, 0.0}, t.valid));
  }
  return m;
}

sensor_msgs::CameraInfo ToCameraInfo(const CameraModel& camera) {
  sensor_msgs::CameraInfo info;
  info.header.frame_id = frames::kFrontCameraOptical;
  info.width = camera.width;
  info.height = camera.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(camera.D.begin(), camera.D.end());
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      info.K[3 * r + c] = camera.K(r, c);
      info.R[3 * r + c] = r == c ? 1.0 : 0.0;
      info.P[4 * r + c] = camera.K(r, c);  // monocular: P = [K | 0]
    }
  }
  return info;
}

}  // namespace imav::sim
