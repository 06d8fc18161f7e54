// The on-board controller's state machine and its refusal of bad commands.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim_fixture.h"

namespace imav::sim {
namespace {

using test::Command;
using test::MakeSim;
using test::StepUntil;

TEST(SanitiseCommand, ClampsOutOfRangeComponentsAndNamesThem) {
  VelocityCommand in = Command(3.0, -0.5, -20.0, 0.2), out;
  std::string warning;
  ASSERT_TRUE(SanitiseCommand(in, &out, &warning));
  EXPECT_EQ(out.linear_x, 1.0);
  EXPECT_EQ(out.linear_y, -0.5);
  EXPECT_EQ(out.linear_z, -1.0);
  EXPECT_EQ(out.angular_z, 0.2);
  EXPECT_NE(warning.find("linear.x=3"), std::string::npos) << warning;
  EXPECT_NE(warning.find("linear.z=-20"), std::string::npos) << warning;
  EXPECT_EQ(warning.find("linear.y"), std::string::npos) << warning;
}

TEST(SanitiseCommand, RefusesNanAndInfinity) {
  VelocityCommand out = Command(0.1, 0.2, 0.3, 0.4);
  const VelocityCommand before = out;
  std::string warning;
  EXPECT_FALSE(SanitiseCommand(Command(std::nan(""), 0, 0, 0), &out, &warning));
  EXPECT_NE(warning.find("linear.x"), std::string::npos) << warning;
  EXPECT_FALSE(SanitiseCommand(Command(0, 0, 0, std::numeric_limits<double>::infinity()), &out, &warning));
  EXPECT_NE(warning.find("angular.z"), std::string::npos) << warning;
  EXPECT_EQ(out.linear_x, before.linear_x);
  EXPECT_EQ(out.angular_z, before.angular_z);
}

TEST(SanitiseCommand, InRangeIsSilent) {
  VelocityCommand out;
  std::string warning = "stale";
  ASSERT_TRUE(SanitiseCommand(Command(1.0, -1.0, 0.5, 0), &out, &warning));
  EXPECT_TRUE(warning.empty());
}

TEST(StateMachine, TakeoffHoverFlyLand) {
  auto sim = MakeSim(SimulatorConfig());
  EXPECT_EQ(sim->State(), FlightState::kLanded);
  ASSERT_TRUE(sim->Takeoff().accepted);
  EXPECT_EQ(sim->State(), FlightState::kTakingOff);
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return sim->State() == FlightState::kHovering; }, 10.0));
  EXPECT_NEAR(sim->TrueState().position.z(), sim->Config().firmware.takeoff_altitude, 0.05);
  sim->SetCommand(Command(0.3, 0, 0, 0));
  StepUntil(sim.get(), [] { return false; }, 0.01);
  EXPECT_EQ(sim->State(), FlightState::kFlying);
  sim->SetCommand(VelocityCommand());
  StepUntil(sim.get(), [] { return false; }, 0.01);
  EXPECT_EQ(sim->State(), FlightState::kHovering);
  ASSERT_TRUE(sim->Land().accepted);
  EXPECT_EQ(sim->State(), FlightState::kLanding);
  ASSERT_TRUE(StepUntil(sim.get(), [&] { return sim->State() == FlightState::kLanded; }, 10.0));
  EXPECT_LT(sim->TrueState().position.z(), sim->Config().airframe.hull_size.z());
  EXPECT_EQ(sim->CollisionCount(), 0u);
}

TEST(StateMachine, TakeoffWhileFlyingAndLandWhileLandedAreIgnoredWithAReason) {
  auto sim = MakeSim(SimulatorConfig());
  const RequestResult land = sim->Land();
  EXPECT_FALSE(land.accepted);
  EXPECT_NE(land.message.find("LANDED"), std::string::npos) << land.message;
  EXPECT_EQ(sim->State(), FlightState::kLanded);
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  const double z = sim->TrueState().position.z();
  const RequestResult again = sim->Takeoff();
  EXPECT_FALSE(again.accepted);
  EXPECT_NE(again.message.find("already in the air"), std::string::npos) << again.message;
  StepUntil(sim.get(), [] { return false; }, 1.0);
  EXPECT_EQ(sim->State(), FlightState::kHovering);
  EXPECT_NEAR(sim->TrueState().position.z(), z, 0.02);
}

TEST(StateMachine, CommandsOnTheGroundDoNothing) {
  auto sim = MakeSim(SimulatorConfig());
  const Eigen::Vector3d p0 = sim->TrueState().position;
  sim->SetCommand(Command(1, 1, 1, 1));
  StepUntil(sim.get(), [] { return false; }, 1.0);
  EXPECT_EQ(sim->State(), FlightState::kLanded);
  EXPECT_LT((sim->TrueState().position - p0).norm(), 1e-3);
}

TEST(StateMachine, ResetInTheAirIsAnEmergencyStopAndResetAfterCrashLands) {
  auto sim = MakeSim(SimulatorConfig());
  EXPECT_FALSE(sim->Reset().accepted);  // landed: nothing to reset
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  ASSERT_TRUE(sim->Reset().accepted);
  EXPECT_EQ(sim->State(), FlightState::kCrashed);
  EXPECT_FALSE(sim->Takeoff().accepted);
  StepUntil(sim.get(), [] { return false; }, 1.5);  // falls 1 m with the motors off
  const Eigen::Vector3d fallen = sim->TrueState().position;
  EXPECT_LT(fallen.z(), 0.3);
  ASSERT_TRUE(sim->Reset().accepted);
  EXPECT_EQ(sim->State(), FlightState::kLanded);
  EXPECT_NEAR(sim->TrueState().position.x(), fallen.x(), 1e-9);
  EXPECT_NEAR(sim->TrueState().position.z(), sim->Config().airframe.hull_size.z() / 2, 1e-9);
  EXPECT_TRUE(sim->Takeoff().accepted);
}

TEST(BadInput, NanCommandIsNeverIntegrated) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  VelocityCommand applied;
  std::string warning;
  EXPECT_FALSE(SanitiseCommand(Command(std::nan(""), 0, std::nan(""), 0), &applied, &warning));
  sim->SetCommand(applied);  // still the previous (zero) command
  StepUntil(sim.get(), [] { return false; }, 1.0);
  EXPECT_TRUE(sim->TrueState().position.allFinite());
  EXPECT_EQ(sim->State(), FlightState::kHovering);
}

TEST(BadInput, HugeCommandFliesAtTheLimits) {
  auto sim = MakeSim(SimulatorConfig());
  ASSERT_TRUE(test::TakeOffAndHover(sim.get()));
  VelocityCommand applied;
  std::string warning;
  ASSERT_TRUE(SanitiseCommand(Command(1e9, 0, 0, 0), &applied, &warning));
  EXPECT_FALSE(warning.empty());
  sim->SetCommand(applied);
  StepUntil(sim.get(), [] { return false; }, 0.5);
  const double pitch = RollPitchYaw(sim->TrueState().orientation.toRotationMatrix()).y();
  EXPECT_NEAR(pitch, sim->Config().firmware.max_tilt, 0.03 * sim->Config().firmware.max_tilt);
}

TEST(BadInput, InvalidConfigurationIsNamed) {
  SimulatorConfig c;
  EXPECT_EQ(ValidateConfig(c), "");
  c.imu.rate = -1;
  c.camera_rate = std::nan("");
  const std::string e = ValidateConfig(c);
  EXPECT_NE(e.find("imu_rate"), std::string::npos) << e;
  EXPECT_NE(e.find("camera_rate"), std::string::npos) << e;
}

TEST(BadInput, BlurLongerThanTheCameraPeriodIsRefused) {
  SimulatorConfig c;
  c.render.motion_blur_samples = 4;
  c.render.exposure_time = 0.05;
  EXPECT_NE(ValidateConfig(c).find("exposure_time"), std::string::npos);
  c.render.exposure_time = 0.01;
  EXPECT_EQ(ValidateConfig(c), "");
}

}  // namespace
}  // namespace imav::sim
