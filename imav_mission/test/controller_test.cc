#include "imav_mission/controller.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "drone_model.h"

namespace imav::mission {
namespace {

using testing::DroneModel;
constexpr double kDt = 1.0 / 30.0;  // the camera period: one command per frame
constexpr double kPi = 3.14159265358979323846;

struct Trace {
  double max_overshoot = 0.0;  // m past the target along the step
  double max_speed = 0.0;      // m/s horizontal
  double max_fraction = 0.0;   // largest |cmd| component
};

Trace Fly(DroneModel* drone, PositionController* controller, const Target& target, double seconds,
          const Eigen::Vector3d& step_direction) {
  Trace trace;
  for (int i = 0; i < static_cast<int>(seconds / kDt); ++i) {
    const Command cmd = controller->Update(drone->state(), target, kDt);
    trace.max_fraction = std::max({trace.max_fraction, std::abs(cmd.forward), std::abs(cmd.left), std::abs(cmd.up),
                                   std::abs(cmd.yaw_rate)});
    drone->Advance(cmd, kDt);
    trace.max_overshoot = std::max(trace.max_overshoot, (drone->position - target.position).dot(step_direction));
    trace.max_speed = std::max(trace.max_speed, drone->velocity.head<2>().norm());
  }
  return trace;
}

TEST(Controller, HorizontalStepSettlesWithoutMuchOvershoot) {
  const ControllerGains gains;
  DroneModel drone;
  PositionController controller(gains, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(2.0, 0.0, 1.0);
  const Trace trace = Fly(&drone, &controller, target, 10.0, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(drone.position.x(), 2.0, 0.05);
  EXPECT_NEAR(drone.position.y(), 0.0, 0.02);
  EXPECT_LT(drone.velocity.norm(), 0.05);
  EXPECT_LT(trace.max_overshoot, 0.1 * 2.0);                 // under 10 % of the step
  EXPECT_LT(trace.max_speed, gains.max_speed_xy * 1.1);       // the speed limit holds
  EXPECT_LE(trace.max_fraction, 1.0);
}

TEST(Controller, StepIsReachedWithinTheTimeTheSpeedLimitAllows) {
  // 4 m at 0.8 m/s takes 5 s; the exponential tail (1/kp_pos ~ 1.1 s) adds a few time constants.
  const ControllerGains gains;
  DroneModel drone;
  PositionController controller(gains, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(4.0, 0.0, 1.0);
  Fly(&drone, &controller, target, 5.0 + 4.0 / gains.kp_pos_xy, Eigen::Vector3d::UnitX());
  EXPECT_NEAR(drone.position.x(), 4.0, 0.1);
}

TEST(Controller, VelocitySetPointRampsAtTheAccelerationLimit) {
  // From rest towards a far target, the speed may grow no faster than max_accel_xy (plus the small
  // lag of the tilt), so a start is gentle.
  const ControllerGains gains;
  DroneModel drone;
  PositionController controller(gains, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(10.0, 0.0, 1.0);
  for (int i = 1; i <= 30; ++i) {
    drone.Advance(controller.Update(drone.state(), target, kDt), kDt);
    EXPECT_LE(drone.velocity.x(), gains.max_accel_xy * i * kDt + 0.02) << i;
  }
  EXPECT_GT(drone.velocity.x(), 0.5 * gains.max_accel_xy * 1.0);  // but it does accelerate
}

TEST(Controller, CommandsAreInTheBodyFrame) {
  // Facing +y (yaw 90 deg), a target at +x world lies to the drone's right: negative "left".
  PositionController controller(ControllerGains{}, DroneLimits{});
  State state;
  state.yaw = kPi / 2;
  Target target;
  target.position = Eigen::Vector3d(1.0, 0.0, 0.0);
  target.yaw = kPi / 2;
  const Command cmd = controller.Update(state, target, kDt);
  EXPECT_LT(cmd.left, -0.01);
  EXPECT_NEAR(cmd.forward, 0.0, 1e-9);
  // Facing +x, the same target is straight ahead.
  PositionController ahead(ControllerGains{}, DroneLimits{});
  target.yaw = 0.0;
  state.yaw = 0.0;
  const Command fwd = ahead.Update(state, target, kDt);
  EXPECT_GT(fwd.forward, 0.01);
  EXPECT_NEAR(fwd.left, 0.0, 1e-9);
}

TEST(Controller, RotatedDroneConvergesToo) {
  DroneModel drone;
  drone.yaw = 2.0;
  PositionController controller(ControllerGains{}, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(-1.5, 2.0, 1.0);
  target.yaw = 2.0;
  Fly(&drone, &controller, target, 12.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR((drone.position - target.position).norm(), 0.0, 0.05);
}

TEST(Controller, FarTargetSaturatesButStaysInRange) {
  const ControllerGains gains;
  DroneModel drone;
  PositionController controller(gains, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(100.0, -100.0, 3.0);
  target.yaw = 3.0;
  const Trace trace = Fly(&drone, &controller, target, 10.0, Eigen::Vector3d::Zero());
  EXPECT_LE(trace.max_fraction, 1.0);
  EXPECT_NEAR(drone.velocity.head<2>().norm(), gains.max_speed_xy, 0.05 * gains.max_speed_xy);
  EXPECT_LE(std::abs(drone.velocity.z()), gains.max_speed_z + 1e-6);
}

TEST(Controller, TargetSpeedLimitIsRespected) {
  DroneModel drone;
  PositionController controller(ControllerGains{}, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(10.0, 0.0, 1.0);
  target.max_speed_xy = 0.3;
  const Trace trace = Fly(&drone, &controller, target, 10.0, Eigen::Vector3d::UnitX());
  EXPECT_LT(trace.max_speed, 0.3 * 1.1);
  EXPECT_GT(trace.max_speed, 0.3 * 0.9);
}

TEST(Controller, FeedForwardTracksAMovingTargetWithSmallLag) {
  // A target moving at 0.4 m/s (the crossing): with feed-forward the lag is small.
  const ControllerGains gains;
  DroneModel drone;
  PositionController controller(gains, drone.limits);
  double worst = 0.0;
  for (int i = 0; i < 300; ++i) {
    Target target;
    target.position = Eigen::Vector3d(0.4 * i * kDt, 0.0, 1.0);
    target.velocity = Eigen::Vector3d(0.4, 0.0, 0.0);
    target.max_speed_xy = 0.6;
    const Command cmd = controller.Update(drone.state(), target, kDt);
    drone.Advance(cmd, kDt);
    if (i > 150) worst = std::max(worst, std::abs(drone.position.x() - 0.4 * (i + 1) * kDt));
  }
  EXPECT_LT(worst, 0.1);
}

TEST(Controller, IntegralRemovesSteadyErrorUnderWind) {
  DroneModel drone;
  drone.disturbance = Eigen::Vector3d(0.3, -0.2, 0.0);
  PositionController controller(ControllerGains{}, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(0.0, 0.0, 1.0);
  Fly(&drone, &controller, target, 30.0, Eigen::Vector3d::Zero());
  EXPECT_LT((drone.position - target.position).head<2>().norm(), 0.03);
}

TEST(Controller, AntiWindupBoundsTheIntegralAndTheOvershoot) {
  const ControllerGains gains;
  DroneModel drone;
  drone.stuck = true;  // against an obstacle: the error cannot shrink
  PositionController controller(gains, drone.limits);
  Target target;
  target.position = Eigen::Vector3d(1.0, 0.0, 1.0);
  Fly(&drone, &controller, target, 20.0, Eigen::Vector3d::UnitX());
  EXPECT_LE(controller.Integral().norm(), gains.integral_limit + 1e-9);
  drone.stuck = false;
  const Trace trace = Fly(&drone, &controller, target, 20.0, Eigen::Vector3d::UnitX());
  EXPECT_LT(trace.max_overshoot, 0.3);
  EXPECT_NEAR(drone.position.x(), 1.0, 0.05);
}

TEST(Controller, AltitudeStep) {
  const ControllerGains gains;
  DroneModel drone;
  const DroneLimits limits;
  PositionController controller(gains, limits);
  Target target;
  target.position = Eigen::Vector3d(0.0, 0.0, 2.0);
  const Trace trace = Fly(&drone, &controller, target, 6.0, Eigen::Vector3d::UnitZ());
  EXPECT_NEAR(drone.position.z(), 2.0, 0.05);
  EXPECT_LT(trace.max_overshoot, 0.1);
  EXPECT_LE(std::abs(drone.velocity.z()), gains.max_speed_z + 1e-6);
}

TEST(Controller, YawTurnsTheShortWayAcrossPi) {
  DroneModel drone;
  drone.yaw = 170.0 * kPi / 180.0;
  PositionController controller(ControllerGains{}, drone.limits);
  Target target;
  target.position = drone.position;
  target.yaw = -170.0 * kPi / 180.0;
  const Command first = controller.Update(drone.state(), target, kDt);
  EXPECT_GT(first.yaw_rate, 0.0);  // +20 deg through pi, not -340 deg
  Fly(&drone, &controller, target, 5.0, Eigen::Vector3d::Zero());
  EXPECT_NEAR(WrapAngle(drone.yaw - target.yaw), 0.0, 1.0 * kPi / 180.0);
}

TEST(Controller, BadInputGivesTheDronesOwnHover) {
  PositionController controller(ControllerGains{}, DroneLimits{});
  State state;
  Target target;
  target.position = Eigen::Vector3d(5.0, 0.0, 1.0);
  state.position.x() = std::numeric_limits<double>::quiet_NaN();
  for (double dt : {kDt, 0.0, -1.0}) {
    if (dt != kDt) state.position.x() = 0.0;
    const Command cmd = controller.Update(state, target, dt);
    EXPECT_EQ(cmd.forward, 0.0);
    EXPECT_EQ(cmd.left, 0.0);
    EXPECT_EQ(cmd.up, 0.0);
    EXPECT_EQ(cmd.yaw_rate, 0.0);
  }
}

TEST(Controller, Validation) {
  EXPECT_EQ(ValidateGains(ControllerGains{}), "");
  EXPECT_EQ(ValidateLimits(DroneLimits{}), "");
  ControllerGains g;
  g.kp_pos_xy = -1.0;
  EXPECT_NE(ValidateGains(g), "");
  DroneLimits l;
  l.max_tilt = 2.0;
  EXPECT_NE(ValidateLimits(l), "");
}

TEST(WrapAngle, Range) {
  EXPECT_NEAR(WrapAngle(3 * kPi / 2), -kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(-3 * kPi / 2), kPi / 2, 1e-12);
  EXPECT_NEAR(WrapAngle(kPi), kPi, 1e-12);
  EXPECT_NEAR(WrapAngle(-kPi), kPi, 1e-12);
}

}  // namespace
}  // namespace imav::mission
