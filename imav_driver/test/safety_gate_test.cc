#include "imav_driver/safety_gate.h"

#include <gtest/gtest.h>

#include <cmath>

#include "imav_common/config_paths.h"

namespace imav::driver {
namespace {

constexpr uint32_t kLanded = 2, kFlying = 3, kHovering = 4;

Geofence Box10() { return Geofence{Eigen::Vector3d(-2, -6, -2), Eigen::Vector3d(15.9, 6, 3)}; }

// A gate whose streams are fresh at t and which has flown up, calibrated.
SafetyOptions HalfSecond() {
  SafetyOptions o;
  o.watchdog_s = 0.5;
  return o;
}

SafetyGate Flying(double t, const SafetyOptions& o = HalfSecond()) {
  SafetyGate g(o, Box10());
  g.Calibrated("");
  g.Navdata(t, kFlying, 80.0);
  g.Image(t);
  g.Position(t, Eigen::Vector3d(1, 0, 1));
  return g;
}

TEST(Geofence, FromTheArenaHoldsTheMissionAndNotTheRoofOrBeyondTheBackWall) {
  const Arena arena = LoadArena(DefaultArenaPath());
  const Geofence f = GeofenceFromArena(arena, 2.0);
  EXPECT_TRUE(f.Contains(Eigen::Vector3d(0, 0, 0)));        // take-off
  EXPECT_TRUE(f.Contains(Eigen::Vector3d(12.5, -1.5, 1.5)));  // over the landing zone inside
  EXPECT_FALSE(f.Contains(Eigen::Vector3d(-2.5, 0, 1)));    // 2.5 m behind the take-off point
  EXPECT_FALSE(f.Contains(Eigen::Vector3d(5, 6.5, 1)));     // 2.5 m beside the house
  EXPECT_FALSE(f.Contains(Eigen::Vector3d(5, 0, 3.2)));     // above the roof's height
  EXPECT_FALSE(f.Contains(Eigen::Vector3d(15.95, 0, 1)));   // in the back wall
  EXPECT_FALSE(f.Contains(Eigen::Vector3d(NAN, 0, 1)));     // no estimate is no position
}

TEST(Calibration, PresentAndTheStreamsSize) {
  Calibration c{640, 360, 564.45, 562.40, 324.24, 194.37};
  EXPECT_EQ(CheckCalibration(c, 640, 360), "");
  EXPECT_NE(CheckCalibration(c, 1280, 720).find("640x360 images, the stream's are 1280x720"), std::string::npos);
  Calibration none{640, 360, 0, 0, 0, 0};
  EXPECT_NE(CheckCalibration(none, 640, 360).find("no calibration"), std::string::npos);
  Calibration nan{640, 360, NAN, 1, 1, 1};
  EXPECT_NE(CheckCalibration(nan, 640, 360).find("not finite"), std::string::npos);
  Calibration off{640, 360, 564, 562, 700, 194};
  EXPECT_NE(CheckCalibration(off, 640, 360).find("principal point"), std::string::npos);
}

TEST(SafetyGate, TakeoffNeedsCalibrationFreshStreamsAndBattery) {
  SafetyGate g(HalfSecond(), Box10());
  g.Navdata(0.0, kLanded, 80.0);
  g.Image(0.0);
  EXPECT_FALSE(g.Takeoff(0.0));
  EXPECT_NE(g.reason().find("calibration"), std::string::npos) << g.reason();
  g.Calibrated("");
  EXPECT_FALSE(g.Takeoff(0.1));
  EXPECT_NE(g.reason().find("no estimate"), std::string::npos) << g.reason();
  g.Position(0.1, Eigen::Vector3d(0, 0, 0.05));
  EXPECT_TRUE(g.Takeoff(0.1));
  EXPECT_FALSE(g.Takeoff(1.0));  // 1 s without images or navdata
  g.Navdata(1.0, kLanded, 15.0);
  g.Image(1.0);
  EXPECT_FALSE(g.Takeoff(1.0));
  EXPECT_NE(g.reason().find("battery"), std::string::npos) << g.reason();
}

TEST(SafetyGate, AutonomyPassesWhileAllIsWell) {
  SafetyGate g = Flying(0.0);
  const auto c = g.Autonomy(0.0, Command{0.5, 0, 0, 0});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->x, 0.5);
  const SafetyGate::Actions a = g.Tick(0.01);
  EXPECT_FALSE(a.command);
  EXPECT_FALSE(a.land);
  EXPECT_EQ(g.mode(), SafetyMode::kAutonomous);
}

TEST(SafetyGate, LeavingTheFenceStopsAndLands) {
  SafetyGate g = Flying(0.0);
  g.Position(0.0, Eigen::Vector3d(-2.1, 0, 1));
  const SafetyGate::Actions a = g.Tick(0.0);
  ASSERT_TRUE(a.command);
  EXPECT_EQ(a.command->x, 0.0);
  EXPECT_TRUE(a.land);
  EXPECT_EQ(g.mode(), SafetyMode::kFailsafe);
  EXPECT_NE(g.reason().find("geofence"), std::string::npos);
  EXPECT_FALSE(g.Autonomy(0.1, Command{0.5, 0, 0, 0}));  // latched
  g.Position(0.1, Eigen::Vector3d(0, 0, 1));
  g.Navdata(0.5, kFlying, 80);
  g.Image(0.5);
  EXPECT_FALSE(g.Tick(0.5).land);  // repeated every land_repeat_s (1 s), not every tick
  g.Navdata(1.0, kFlying, 80);
  g.Image(1.0);
  EXPECT_TRUE(g.Tick(1.0).land);
  EXPECT_EQ(g.mode(), SafetyMode::kFailsafe);  // back inside, still landing
  g.Navdata(1.1, kLanded, 80);
  g.Image(1.1);
  g.Tick(1.1);
  EXPECT_EQ(g.mode(), SafetyMode::kFailsafe);  // on the ground: still latched
  EXPECT_FALSE(g.Takeoff(1.1));                 // the mission's retry does not fly again
  EXPECT_NE(g.reason().find("geofence"), std::string::npos);
}

TEST(SafetyGate, WatchdogHoversThenLands) {
  SafetyGate g = Flying(0.0, HalfSecond());  // 0.5 s, then 2 s of hover
  g.Navdata(0.6, kFlying, 80);  // navdata goes on, images stop at 0
  SafetyGate::Actions a = g.Tick(0.6);
  ASSERT_TRUE(a.command);
  EXPECT_FALSE(a.land);
  EXPECT_EQ(g.mode(), SafetyMode::kHold);
  EXPECT_EQ(g.reason(), "watchdog: no image");
  EXPECT_FALSE(g.Autonomy(0.6, Command{0.5, 0, 0, 0}));
  g.Navdata(2.5, kFlying, 80);
  EXPECT_FALSE(g.Tick(2.5).land);  // 1.9 s of hover
  g.Navdata(2.65, kFlying, 80);
  a = g.Tick(2.65);
  EXPECT_TRUE(a.land);
  EXPECT_EQ(g.mode(), SafetyMode::kFailsafe);
}

TEST(SafetyGate, WatchdogReleasesWhenTheStreamsComeBackInTime) {
  SafetyGate g = Flying(0.0);
  g.Image(0.7);  // navdata silent
  g.Tick(0.7);
  EXPECT_EQ(g.mode(), SafetyMode::kHold);
  EXPECT_EQ(g.reason(), "watchdog: no navdata");
  g.Navdata(1.0, kHovering, 80);
  g.Image(1.0);
  g.Tick(1.0);
  EXPECT_EQ(g.mode(), SafetyMode::kAutonomous);
}

TEST(SafetyGate, BatteryFloorLands) {
  SafetyGate g = Flying(0.0);
  g.Navdata(0.1, kFlying, 19.5);
  g.Image(0.1);
  EXPECT_TRUE(g.Tick(0.1).land);
  EXPECT_NE(g.reason().find("battery"), std::string::npos);
}

TEST(SafetyGate, ManualTakesPrecedenceUntilReleased) {
  SafetyGate g = Flying(0.0);
  std::string message;
  EXPECT_FALSE(g.Release(&message));
  const Command c = g.Manual(0.0, Command{0, 0.3, 0, 0});
  EXPECT_EQ(c.y, 0.3);
  EXPECT_EQ(g.mode(), SafetyMode::kManual);
  EXPECT_FALSE(g.Autonomy(0.1, Command{0.5, 0, 0, 0}));
  EXPECT_FALSE(g.Land(0.1));   // the pilot flies
  g.Position(0.2, Eigen::Vector3d(-3, 0, 1));
  EXPECT_FALSE(g.Tick(0.2).land);  // no failsafe against the pilot
  EXPECT_TRUE(g.Tick(0.6).command);  // the stick went silent: hover
  EXPECT_TRUE(g.Release(&message));
  EXPECT_EQ(g.mode(), SafetyMode::kAutonomous);
}

TEST(SafetyGate, ResetNeverInFlight) {
  SafetyGate g = Flying(0.0);
  std::string message;
  EXPECT_FALSE(g.Reset(0.1, &message));
  EXPECT_NE(message.find("in the air"), std::string::npos);
  for (uint32_t s : {3u, 4u, 6u, 7u, 8u, 9u, 12u}) {
    g.Navdata(0.2, s, 80);
    EXPECT_FALSE(g.Reset(0.2, &message)) << s;
  }
  g.Navdata(0.3, kLanded, 80);
  EXPECT_TRUE(g.Reset(0.3, &message)) << message;
  EXPECT_FALSE(g.Reset(1.0, &message));  // navdata 0.7 s old: state unknown
  g.Navdata(1.0, 0, 80);                 // emergency: the drone reports unknown, on the ground
  EXPECT_TRUE(g.Reset(1.0, &message));
}

TEST(SafetyGate, OptionsAreChecked) {
  SafetyOptions o;
  EXPECT_EQ(ValidateOptions(o), "");
  o.watchdog_s = 0;
  EXPECT_NE(ValidateOptions(o), "");
  o = SafetyOptions{};
  o.battery_floor = NAN;
  EXPECT_NE(ValidateOptions(o), "");
}

}  // namespace
}  // namespace imav::driver
