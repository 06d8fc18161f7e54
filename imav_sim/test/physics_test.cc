// The rigid body and its contacts, with and without the on-board controller.
#include <gtest/gtest.h>

#include <cmath>

#include "imav_sim/physics.h"
#include "sim_fixture.h"

namespace imav::sim {
namespace {

using test::Command;
using test::MakeSim;
using test::SharedWorld;
using test::StepUntil;

TEST(Physics, FreeFallMatchesGravity) {
  AirframeParams air;
  air.drag_vertical = 0.0;  // vacuum: the body is released above the arena with no thrust
  const double dt = 1e-3;
  Physics physics(SharedWorld().arena, air, dt);
  physics.SetPose({0, 0, 20.0}, Eigen::Quaterniond::Identity());
  const int steps = 1000;
  for (int i = 0; i < steps; ++i) physics.Step(0.0, Eigen::Vector3d::Zero(), nullptr);
  const double t = steps * dt;
  const BodyState s = physics.State();
  EXPECT_NEAR(s.velocity.z(), -air.gravity * t, 1e-9);
  // Semi-implicit Euler: z_n = z0 - g dt^2 n (n + 1) / 2, i.e. 0.5 g t^2 plus 0.5 g dt t.
  EXPECT_NEAR(s.position.z(), 20.0 - 0.5 * air.gravity * t * t, 0.5 * air.gravity * dt * t * 1.001);
  EXPECT_NEAR(s.position.x(), 0.0, 1e-12);
  EXPECT_FALSE(physics.TouchingGround());
}

TEST(Physics, RestsOnTheGround) {
  Physics physics(SharedWorld().arena, AirframeParams(), 1e-3);
  physics.SetPose({0, 0, 0.3}, Eigen::Quaterniond::Identity());
  std::vector<ContactBegin> begun;
  for (int i = 0; i < 2000; ++i) physics.Step(0.0, Eigen::Vector3d::Zero(), &begun);
  const BodyState s = physics.State();
  EXPECT_TRUE(physics.TouchingGround());
  EXPECT_NEAR(s.position.z(), AirframeParams().hull_size.z() / 2, 5e-3);
  EXPECT_LT(s.velocity.norm(), 1e-2);
  ASSERT_FALSE(begun.empty());
  EXPECT_EQ(begun.front().with, "ground");
}

TEST(Flight, HoverHoldsAltitudeForTenSeconds) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  const double z0 = sim->TrueState().position.z();
  EXPECT_NEAR(z0, sim->Config().firmware.takeoff_altitude, 0.05);
  double worst = 0.0;
  StepUntil(sim.get(), [&] {
    worst = std::max(worst, std::abs(sim->TrueState().position.z() - z0));
    return false;
  }, 10.0);
  EXPECT_LT(worst, 0.05);
  EXPECT_EQ(sim->State(), FlightState::kHovering);
  EXPECT_EQ(sim->CollisionCount(), 0u);
}

// Time for `value(t)` to reach 1 - 1/e of `target`, measured from now.
double TimeConstant(Simulator* sim, const std::function<double()>& value, double target) {
  const double t0 = sim->Now();
  StepUntil(sim, [&] { return value() / target >= 1.0 - std::exp(-1.0); }, 2.0);
  return sim->Now() - t0;
}

TEST(Flight, PitchStepFollowsTheFirstOrderModel) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  StepUntil(sim.get(), [] { return false; }, 2.0);  // let take-off's velocity hold settle
  const double pitch0 = RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).y();
  sim->SetCommand(Command(0.5, 0, 0, 0));
  const double target = 0.5 * sim->Config().firmware.max_tilt;
  const double tau = TimeConstant(sim.get(), [&] {
    return RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).y() - pitch0;
  }, target - pitch0);
  EXPECT_NEAR(tau, sim->Config().firmware.pitch_tau, 0.1 * sim->Config().firmware.pitch_tau);
  // And it settles on the commanded tilt: forward (nose down, positive pitch in REP-103).
  StepUntil(sim.get(), [] { return false; }, 0.3);
  EXPECT_NEAR(RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).y(), target, 0.02 * target);
  EXPECT_GT(sim->TrueState().velocity.x(), 0.2);
  EXPECT_EQ(sim->State(), FlightState::kFlying);
}

TEST(Flight, RollStepFollowsTheFirstOrderModelAndFliesLeft) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  StepUntil(sim.get(), [] { return false; }, 2.0);
  const double roll0 = RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).x();
  sim->SetCommand(Command(0, 0.5, 0, 0));
  const double target = -0.5 * sim->Config().firmware.max_tilt;  // left = negative roll
  const double tau = TimeConstant(sim.get(), [&] {
    return RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).x() - roll0;
  }, target - roll0);
  EXPECT_NEAR(tau, sim->Config().firmware.roll_tau, 0.1 * sim->Config().firmware.roll_tau);
  StepUntil(sim.get(), [] { return false; }, 0.5);
  EXPECT_GT(sim->TrueState().velocity.y(), 0.2);
}

// Step response of y'' = wn^2 (u - y) - 2 zeta wn y' from rest, underdamped.
double SecondOrderStep(double wn, double zeta, double t) {
  const double wd = wn * std::sqrt(1 - zeta * zeta);
  return 1.0 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
}

TEST(Flight, VerticalSpeedStepFollowsTheSecondOrderModel) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  StepUntil(sim.get(), [] { return false; }, 2.0);
  const FirmwareParams& fw = sim->Config().firmware;
  const double u = 0.5 * fw.max_vertical_speed;
  sim->SetCommand(Command(0, 0, 0.5, 0));
  const double t0 = sim->Now();
  double worst = 0.0;
  StepUntil(sim.get(), [&] {
    const double model = u * SecondOrderStep(fw.vz_wn, fw.vz_zeta, sim->Now() - t0);
    worst = std::max(worst, std::abs(sim->TrueState().velocity.z() - model));
    return false;
  }, 2.0);
  EXPECT_LT(worst, 0.1 * u);
}

TEST(Flight, YawRateStepFollowsTheSecondOrderModelCounterClockwise) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  const FirmwareParams& fw = sim->Config().firmware;
  const double u = 0.5 * fw.max_yaw_rate;
  sim->SetCommand(Command(0, 0, 0, 0.5));
  const double t0 = sim->Now();
  double worst = 0.0;
  StepUntil(sim.get(), [&] {
    const BodyState s = sim->TrueState();
    const double yaw_rate = (s.orientation * s.angular_velocity).z();
    worst = std::max(worst, std::abs(yaw_rate - u * SecondOrderStep(fw.yaw_rate_wn, fw.yaw_rate_zeta, sim->Now() - t0)));
    return false;
  }, 1.5);
  EXPECT_LT(worst, 0.1 * u);
}

// Climbs to about `z` with a slow vertical-speed command, then hovers until still.
void ClimbTo(Simulator* sim, double z) {
  sim->SetCommand(Command(0, 0, 0.2, 0));
  // The second-order response carries the drone on by about 1.5 cm after the command ends.
  StepUntil(sim, [&] { return sim->TrueState().position.z() >= z - 0.015; }, 20.0);
  sim->SetCommand(VelocityCommand());
  StepUntil(sim, [] { return false; }, 2.0);
}

TEST(Flight, FlyingIntoTheWallIsACollisionAndACrash) {
  SimulatorConfig config;
  config.start_position = {6.0, 0.0, 0.0};  // façade wall between door and window straight ahead
  auto sim = MakeSim(config);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  sim->SetCommand(Command(1.0, 0, 0, 0));
  PeriodOutput out;
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return !out.collisions.empty(); }, 10.0, &out));
  const CollisionEvent& e = out.collisions.front();
  EXPECT_EQ(e.with, "wall");
  EXPECT_EQ(e.count, 1u);
  // Full tilt over 4 m reaches about 1.5 m/s against the drag: beyond crash_speed.
  EXPECT_GT(e.impact_speed, sim->Config().firmware.crash_speed);
  EXPECT_TRUE(e.crashed);
  EXPECT_EQ(sim->State(), FlightState::kCrashed);
  EXPECT_LT(sim->TrueState().position.x(), SharedWorld().arena.FacadeX());
}

TEST(Flight, GentleTouchOfTheWallIsACollisionWithoutCrash) {
  SimulatorConfig config;
  config.start_position = {9.3, 0.0, 0.0};
  auto sim = MakeSim(config);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  sim->SetCommand(Command(0.15, 0, 0, 0));
  PeriodOutput out;
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return !out.collisions.empty(); }, 10.0, &out));
  EXPECT_EQ(out.collisions.front().with, "wall");
  EXPECT_LT(out.collisions.front().impact_speed, sim->Config().firmware.crash_speed);
  EXPECT_FALSE(out.collisions.front().crashed);
  EXPECT_NE(sim->State(), FlightState::kCrashed);
}

TEST(Flight, ThroughTheWindowOpeningIsNoCollision) {
  const Arena& arena = SharedWorld().arena;
  const Eigen::Vector3d centre = arena.window.OpeningCentre(arena.FacadeX());
  SimulatorConfig config;
  config.start_position = {arena.FacadeX() - 3.0, centre.y(), 0.0};
  auto sim = MakeSim(config);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  ClimbTo(sim.get(), centre.z() - 0.05);
  sim->SetCommand(Command(0.4, 0, 0, 0));
  PeriodOutput out;
  const double inside = arena.FacadeX() + arena.wall_thickness + 1.0;
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return sim->TrueState().position.x() > inside; }, 10.0, &out));
  EXPECT_TRUE(out.collisions.empty()) << out.collisions.front().with << " at " << out.collisions.front().impact_speed;
  EXPECT_EQ(sim->State(), FlightState::kFlying);
}

TEST(Flight, IntoTheWindowFrameIsAFrameCollision) {
  const Arena& arena = SharedWorld().arena;
  SimulatorConfig config;
  // Straight at the window's top bar: its centre height, on the window's axis.
  const FacadeRect& top = arena.window.bars[1];
  config.start_position = {arena.FacadeX() - 2.0, (top.y0 + top.y1) / 2, 0.0};
  auto sim = MakeSim(config);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  ClimbTo(sim.get(), (top.z0 + top.z1) / 2);
  ASSERT_NEAR(sim->TrueState().position.z(), (top.z0 + top.z1) / 2, 0.03);
  sim->SetCommand(Command(0.4, 0, 0, 0));
  PeriodOutput out;
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return !out.collisions.empty(); }, 10.0, &out));
  EXPECT_EQ(out.collisions.front().with, "window_frame");
}

}  // namespace
}  // namespace imav::sim
