// The state machine flown against a simple world: the drone model of drone_model.h, an ideal
// estimate (unless a test degrades it), a camera that sees a landmark when it is in the field of
// view and in front of the façade, and the drone's own take-off and landing behaviour.
#include "imav_mission/state_machine.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <set>

#include "drone_model.h"
#include "imav_common/config_paths.h"
#include "imav_mission/result.h"

namespace imav::mission {
namespace {

constexpr double kDt = 1.0 / 30.0;
constexpr double kHalfFov = 34.0 * 3.14159265358979323846 / 180.0;

struct World {
  Arena arena = LoadArena(DefaultArenaPath());
  MissionSpec spec = LoadMissionSpec(std::string(IMAV_MISSION_CONFIG_DIR) + "/mission.yaml", arena);
  testing::DroneModel drone;
  Flight flight = Flight::kLanded;
  double flight_since = 0.0;
  double t = 0.0;
  double door_seen = kNever, window_seen = kNever, last_image = kNever;
  // What the tests change.
  bool camera_on = true;
  std::set<std::string> hidden;              // landmarks that are never detected
  FilterHealth health = FilterHealth::kRunning;
  double sigma = 0.02;
  bool crashed = false;
  std::function<void(World&)> each_step;     // scripted events
  std::vector<MissionState> visited;

  World() { drone.position = Eigen::Vector3d(0.0, 0.0, 0.0); }

  bool Sees(const Landmark& lm) const {
    if (hidden.count(lm.id) || flight != Flight::kFlying) return false;
    const Eigen::Vector3d d = lm.OpeningCentre(arena.FacadeX()) - drone.position;
    if (d.x() < 1.0) return false;  // too close or past the façade: the frame fills or leaves the view
    const double bearing = std::atan2(d.y(), d.x()) - drone.yaw;
    return std::abs(WrapAngle(bearing)) < kHalfFov;
  }

  Observation Observe() const {
    Observation o;
    o.t = t;
    o.have_estimate = health == FilterHealth::kRunning;
    o.estimate = drone.state();
    o.health = health;
    o.position_sigma = sigma;
    o.flight = crashed ? Flight::kCrashed : flight;
    o.door_seen = door_seen;
    o.window_seen = window_seen;
    o.last_image = last_image;
    o.crashed = crashed;
    return o;
  }

  // Runs until the mission is done or `seconds` pass; returns the mission for inspection.
  void Run(StateMachine* mission, double seconds) {
    for (int i = 0; i < static_cast<int>(seconds / kDt) && !mission->done(); ++i) {
      if (each_step) each_step(*this);
      if (camera_on) {
        last_image = t;
        if (Sees(arena.door)) door_seen = t;
        if (Sees(arena.window)) window_seen = t;
      }
      const Output out = mission->Step(Observe());
      if (visited.empty() || visited.back() != mission->state()) visited.push_back(mission->state());
      if (out.takeoff && flight == Flight::kLanded) SetFlight(Flight::kTakingOff);
      if (out.land && (flight == Flight::kFlying || flight == Flight::kTakingOff)) SetFlight(Flight::kLanding);
      // The drone's on-board behaviour: climb to 1 m on take-off, descend to the floor on landing.
      if (flight == Flight::kTakingOff) {
        drone.position.z() = std::min(1.0, drone.position.z() + 0.5 * kDt);
        if (drone.position.z() >= 1.0) SetFlight(Flight::kFlying);
      } else if (flight == Flight::kLanding) {
        drone.velocity.setZero();
        drone.position.z() = std::max(0.0, drone.position.z() - 0.5 * kDt);
        if (drone.position.z() <= 0.0) SetFlight(Flight::kLanded);
      } else if (flight == Flight::kFlying) {
        drone.Advance(out.cmd, kDt);
      }
      t += kDt;
    }
  }
  void SetFlight(Flight f) {
    flight = f;
    flight_since = t;
  }
  bool Visited(MissionState s) const { return std::find(visited.begin(), visited.end(), s) != visited.end(); }
};

TEST(StateMachine, NominalMissionCrossesTheWindowAndLandsInside) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  ASSERT_TRUE(mission.done());
  EXPECT_EQ(mission.reason(), "completed");
  EXPECT_EQ(mission.entry(), "window");
  EXPECT_TRUE(mission.crossed());
  const std::vector<MissionState> expected = {MissionState::kTakeOff, MissionState::kFindFacade, MissionState::kAlign,
                                              MissionState::kCross,   MissionState::kGoInside,   MissionState::kLand,
                                              MissionState::kDone};
  EXPECT_EQ(w.visited, expected);
  EXPECT_TRUE(LandedInside(w.arena, w.drone.position)) << w.drone.position.transpose();
  FinalTruth truth{true, w.drone.position, 0};
  EXPECT_TRUE(Evaluate(mission, w.arena, truth).success);
}

TEST(StateMachine, TheCrossingPassesThroughTheOpening) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  double worst = 0.0;  // the hull's clearance at the façade plane, worst over the pass
  const FacadeRect o = w.arena.window.opening;
  w.each_step = [&](World& world) {
    const Eigen::Vector3d p = world.drone.position;
    if (std::abs(p.x() - world.arena.FacadeX()) < 0.15) {
      const double margin = std::min({p.y() - o.y0, o.y1 - p.y()}) - w.spec.safety.drone_half_width;
      worst = std::min(worst, margin);
      EXPECT_GT(margin, 0.0) << p.transpose();
      EXPECT_GT(std::min(p.z() - o.z0, o.z1 - p.z()), w.spec.safety.drone_half_height);
    }
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(mission.crossed());
}

TEST(StateMachine, PreferredDoor) {
  World w;
  w.spec.preferred_entry = "door";
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  bool through_door = false;
  w.each_step = [&](World& world) {
    const Eigen::Vector3d p = world.drone.position;
    if (std::abs(p.x() - world.arena.FacadeX()) < 0.05) through_door = std::abs(p.y() - world.arena.door.OpeningCentre(10).y()) < 0.2;
  };
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.entry(), "door");
  EXPECT_EQ(mission.reason(), "completed");
  EXPECT_TRUE(through_door);
}

TEST(StateMachine, FallsBackToTheOtherEntryWhenThePreferredIsNotSeen) {
  World w;
  w.hidden = {"window"};
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.entry(), "door");
  EXPECT_EQ(mission.reason(), "completed");
  bool said = false;
  for (const Decision& d : mission.decisions()) said |= d.text.find("falling back") != std::string::npos;
  EXPECT_TRUE(said);
}

TEST(StateMachine, TurnsTowardsThePreferredEntryBeforeFallingBack) {
  World w;
  w.drone.position = Eigen::Vector3d(4.0, 3.0, 0.0);  // facing +x, the window is 37 deg right: out of view
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 1.0 / 30.0);
  ASSERT_FALSE(w.Sees(w.arena.window));
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.entry(), "window");
  EXPECT_EQ(mission.reason(), "completed");
  bool turned = false;
  for (const Decision& d : mission.decisions()) turned |= d.text.find("turning towards it") != std::string::npos;
  EXPECT_TRUE(turned);
}

TEST(StateMachine, LandmarksLostBeforeTheEntryHoldsAndResumes) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  double lost_at = -1.0;
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kAlign && lost_at < 0.0 && world.t > 6.0) lost_at = world.t;
    const bool dark = lost_at > 0.0 && world.t < lost_at + 3.0;
    world.hidden = dark ? std::set<std::string>{"door", "window"} : std::set<std::string>{};
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(w.Visited(MissionState::kHoldSearch));
  EXPECT_EQ(mission.reason(), "completed");
  EXPECT_TRUE(mission.crossed());
}

TEST(StateMachine, LandmarksLostForGoodLandsOutside) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kAlign) world.hidden = {"door", "window"};
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(w.Visited(MissionState::kHoldSearch));
  EXPECT_EQ(mission.reason(), "landmarks_lost");
  EXPECT_FALSE(mission.crossed());
  EXPECT_LT(w.drone.position.x(), w.arena.FacadeX());
  EXPECT_EQ(w.flight, Flight::kLanded);
}

TEST(StateMachine, CameraCutHoversThenLandsOutside) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kAlign && world.t > 6.0) world.camera_on = false;
  };
  double hover_start = -1.0, land_start = -1.0;
  std::function<void(World&)> script = w.each_step;
  w.each_step = [&](World& world) {
    script(world);
    if (mission.state() == MissionState::kEmergencyHover && hover_start < 0.0) hover_start = world.t;
    if (mission.state() == MissionState::kLand && land_start < 0.0) land_start = world.t;
  };
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.reason(), "camera_lost");
  EXPECT_FALSE(mission.crossed());
  EXPECT_NEAR(land_start - hover_start, w.spec.safety.hover_before_land_s, 2 * kDt);
  EXPECT_EQ(w.flight, Flight::kLanded);
  EXPECT_LT(w.drone.position.x(), w.arena.FacadeX());
}

TEST(StateMachine, EkfLostHoversThenLands) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kAlign && world.t > 6.0) world.health = FilterHealth::kLost;
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(w.Visited(MissionState::kEmergencyHover));
  EXPECT_EQ(mission.reason(), "ekf_lost");
  EXPECT_FALSE(mission.crossed());
  EXPECT_EQ(w.flight, Flight::kLanded);
}

TEST(StateMachine, EkfLostBrieflyBeforeTheEntryResumes) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  double lost_at = -1.0;
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kAlign && lost_at < 0.0 && world.t > 6.0) lost_at = world.t;
    world.health = lost_at > 0.0 && world.t < lost_at + 0.1 ? FilterHealth::kLost : FilterHealth::kRunning;
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(w.Visited(MissionState::kEmergencyHover));
  EXPECT_EQ(mission.reason(), "completed");
  EXPECT_TRUE(mission.crossed());
}

TEST(StateMachine, EkfLostAgainAndAgainLandsAfterTheLastRecovery) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  int hovers = 0;
  MissionState previous = MissionState::kTakeOff;
  w.each_step = [&](World& world) {
    // Lost for 0.1 s every 3 s once aligning: each loss costs a recovery.
    const bool lose = world.t > 6.0 && std::fmod(world.t, 3.0) < 0.1;
    world.health = lose ? FilterHealth::kLost : FilterHealth::kRunning;
    if (mission.state() == MissionState::kEmergencyHover && previous != MissionState::kEmergencyHover) ++hovers;
    previous = mission.state();
  };
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.reason(), "ekf_lost");
  EXPECT_EQ(hovers, w.spec.safety.max_recoveries + 1);
  EXPECT_FALSE(mission.crossed());
  EXPECT_EQ(w.flight, Flight::kLanded);
}

TEST(StateMachine, UncertainEstimateNeverCrosses) {
  World w;
  w.sigma = 0.5;  // far more than the window's 0.24 m clearance allows
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.reason(), "estimate_not_ready");
  EXPECT_FALSE(mission.crossed());
  EXPECT_FALSE(w.Visited(MissionState::kCross));
  EXPECT_EQ(w.flight, Flight::kLanded);
}

TEST(StateMachine, UninitialisedEstimateNeverLeavesTheSearch) {
  World w;
  w.health = FilterHealth::kUninitialised;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.reason(), "facade_not_found");
  EXPECT_FALSE(w.Visited(MissionState::kAlign));
}

TEST(StateMachine, NothingInViewSweepsTheYawThenGivesUp) {
  World w;
  w.hidden = {"door", "window"};
  w.health = FilterHealth::kUninitialised;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  double max_yaw_cmd = 0.0;
  w.Run(&mission, 5.0);
  w.each_step = [&](World& world) {
    (void)world;
  };
  for (int i = 0; i < 30 * 30 && !mission.done(); ++i) {
    Observation o = w.Observe();
    o.last_image = o.t;
    max_yaw_cmd = std::max(max_yaw_cmd, mission.Step(o).cmd.yaw_rate);
    w.t += kDt;
  }
  EXPECT_NEAR(max_yaw_cmd, w.spec.safety.search_yaw_rate, 1e-12);
  w.Run(&mission, 50.0);
  EXPECT_EQ(mission.reason(), "facade_not_found");
}

TEST(StateMachine, MissionTimeoutLands) {
  World w;
  w.spec.safety.mission_timeout_s = 12.0;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  EXPECT_EQ(mission.reason(), "timeout");
  EXPECT_EQ(w.flight, Flight::kLanded);
}

TEST(StateMachine, CrashEndsTheMission) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.each_step = [&](World& world) {
    if (world.t > 10.0) world.crashed = true;
  };
  w.Run(&mission, 200.0);
  EXPECT_TRUE(mission.done());
  EXPECT_EQ(mission.reason(), "crashed");
  EXPECT_LT(w.t, 10.0 + 2 * kDt);
}

TEST(StateMachine, TakeOffNeverConfirmed) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  int takeoffs = 0;
  for (int i = 0; i < 30 * 30 && !mission.done(); ++i) {
    Observation o = w.Observe();  // stays landed whatever is sent
    o.last_image = o.t;
    const Output out = mission.Step(o);
    takeoffs += out.takeoff;
    w.t += kDt;
  }
  EXPECT_EQ(mission.reason(), "takeoff_failed");
  EXPECT_GE(takeoffs, 5);  // re-sent about once a second
}

TEST(StateMachine, OffAxisBeforeTheFacadeGoesBackToTheAlignment) {
  World w;
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  bool pushed = false;
  w.each_step = [&](World& world) {
    if (mission.state() == MissionState::kCross && !pushed) {
      world.drone.position.y() += 0.5;  // a gust
      pushed = true;
    }
  };
  w.Run(&mission, 200.0);
  bool back = false;
  for (size_t i = 1; i < w.visited.size(); ++i) back |= w.visited[i - 1] == MissionState::kCross && w.visited[i] == MissionState::kAlign;
  EXPECT_TRUE(back);
  EXPECT_EQ(mission.reason(), "completed");
}

TEST(StateMachine, GoToPointOutside) {
  World w;
  w.spec = ParseMissionSpec(R"(
behaviours:
  - take_off: {}
  - find_facade: {}
  - go_to_point: {point: takeoff, altitude: 1.5, tolerance: 0.1}
  - land: {}
)",
                            w.arena);
  w.drone.position = Eigen::Vector3d(1.0, 1.0, 0.0);
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 100.0);
  EXPECT_TRUE(w.Visited(MissionState::kGoToPoint));
  EXPECT_EQ(mission.reason(), "completed");
  EXPECT_LT(w.drone.position.head<2>().norm(), 0.15);
}

TEST(StateMachine, EveryDecisionIsRecordedWithItsState) {
  World w;
  w.hidden = {"window"};
  StateMachine mission(w.spec, w.arena, w.drone.limits);
  w.Run(&mission, 200.0);
  ASSERT_GE(mission.decisions().size(), 6u);
  double t = -1.0;
  for (const Decision& d : mission.decisions()) {
    EXPECT_GE(d.t, t);
    EXPECT_FALSE(d.text.empty());
    t = d.t;
  }
}

}  // namespace
}  // namespace imav::mission
