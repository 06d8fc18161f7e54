#include "imav_driver/navdata_adapter.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace imav::driver {
namespace {

DriverNavdata Hovering() {
  DriverNavdata n;
  n.state = static_cast<uint32_t>(DriverState::kHovering);
  n.battery_percent = 87.0f;
  n.rot_x_deg = 1.5f;
  n.rot_y_deg = -2.0f;
  n.rot_z_deg = 45.0f;
  n.altd_mm = 1234;
  n.vx_mm_s = 250.0f;
  n.vy_mm_s = -40.0f;
  n.vz_mm_s = 5.0f;
  n.az_g = 1.0f;
  return n;
}

TEST(NavdataAdapter, KeepsTheDriversUnitsAndGivesTheAltitudeInMetres) {
  StackNavdata out;
  std::string error;
  ASSERT_TRUE(AdaptNavdata(Hovering(), AdapterOptions{}, &out, &error)) << error;
  EXPECT_EQ(out.state, 4);
  EXPECT_EQ(out.battery_percent, 87.0f);
  EXPECT_EQ(out.rot_z_deg, 45.0f);
  EXPECT_EQ(out.vx_mm_s, 250.0f);  // the EKF divides by 1000 itself
  EXPECT_EQ(out.vy_mm_s, -40.0f);
  EXPECT_EQ(out.altd_mm, 1234);
  // mm -> m, and vertical -> along the body's down axis (roll 1.5, pitch -2 deg: 0.1 % longer).
  const double cos_tilt = std::cos(1.5 * M_PI / 180.0) * std::cos(2.0 * M_PI / 180.0);
  EXPECT_DOUBLE_EQ(out.altitude_m, 1.234 / cos_tilt);
  EXPECT_NEAR(out.altitude_m, 1.2352, 1e-4);
  EXPECT_EQ(out.az_g, 1.0f);
}

TEST(NavdataAdapter, EveryDriverStateCodePassesUnderItsNumber) {
  for (uint32_t code = 0; code <= kMaxDriverState; ++code) {
    DriverNavdata in = Hovering();
    in.state = code;
    StackNavdata out;
    std::string error;
    ASSERT_TRUE(AdaptNavdata(in, AdapterOptions{}, &out, &error)) << error;
    EXPECT_EQ(out.state, code);
  }
}

TEST(NavdataAdapter, AltitudeOutsideTheSonarsRangeIsInfiniteNeverNaN) {
  AdapterOptions options;  // 0.2 - 3.0 m
  StackNavdata out;
  std::string error;
  DriverNavdata in = Hovering();
  in.rot_x_deg = in.rot_y_deg = 0.0f;
  in.altd_mm = 0;  // on the ground: too near for the ultrasound
  ASSERT_TRUE(AdaptNavdata(in, options, &out, &error));
  EXPECT_TRUE(std::isinf(out.altitude_m) && out.altitude_m < 0);
  in.altd_mm = 200;  // the limit itself is valid
  ASSERT_TRUE(AdaptNavdata(in, options, &out, &error));
  EXPECT_DOUBLE_EQ(out.altitude_m, 0.2);
  in.altd_mm = 3001;
  ASSERT_TRUE(AdaptNavdata(in, options, &out, &error));
  EXPECT_TRUE(std::isinf(out.altitude_m) && out.altitude_m > 0);
}

TEST(NavdataAdapter, TiltLengthensTheRangeAndTooMuchOfItLeavesNone) {
  DriverNavdata in = Hovering();
  in.altd_mm = 1000;
  in.rot_x_deg = 0.0f;
  in.rot_y_deg = 12.0f;  // the indoor maximum tilt: the slant range is 2.2 % longer
  StackNavdata out;
  std::string error;
  ASSERT_TRUE(AdaptNavdata(in, AdapterOptions{}, &out, &error)) << error;
  EXPECT_NEAR(out.altitude_m, 1.0 / std::cos(12.0 * M_PI / 180.0), 1e-6);
  EXPECT_NEAR(out.altitude_m, 1.0223, 1e-4);
  in.rot_x_deg = 61.0f;  // cos < 0.5: the cone misses the floor
  EXPECT_FALSE(AdaptNavdata(in, AdapterOptions{}, &out, &error));
  EXPECT_NE(error.find("tilt"), std::string::npos) << error;
}

TEST(NavdataAdapter, RefusesBadInputWithAReasonAndLeavesTheOutputAlone) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  struct Case {
    const char* what;
    DriverNavdata in;
    const char* needle;
  };
  std::vector<Case> cases;
  DriverNavdata n = Hovering();
  n.state = 10;
  cases.push_back({"state code", n, "state 10"});
  n = Hovering();
  n.vx_mm_s = nan;
  cases.push_back({"NaN velocity", n, "vx"});
  n = Hovering();
  n.rot_z_deg = std::numeric_limits<float>::infinity();
  cases.push_back({"infinite yaw", n, "rotZ"});
  n = Hovering();
  n.altd_mm = -5;
  cases.push_back({"negative altd", n, "altd"});
  n = Hovering();
  n.battery_percent = 120.0f;
  cases.push_back({"battery", n, "batteryPercent"});
  n = Hovering();
  n.vx_mm_s = 16000.0f;  // 16 m/s
  cases.push_back({"speed", n, "speed"});
  for (const Case& c : cases) {
    StackNavdata out;
    out.altitude_m = 42.0;
    std::string error;
    EXPECT_FALSE(AdaptNavdata(c.in, AdapterOptions{}, &out, &error)) << c.what;
    EXPECT_NE(error.find(c.needle), std::string::npos) << c.what << ": " << error;
    EXPECT_EQ(out.altitude_m, 42.0) << c.what;
  }
}

TEST(NavdataAdapter, OptionsAreChecked) {
  AdapterOptions o;
  EXPECT_EQ(ValidateOptions(o), "");
  o.max_altitude_m = 0.1;
  EXPECT_NE(ValidateOptions(o), "");
  o = AdapterOptions{};
  o.max_speed_m_s = std::nan("");
  EXPECT_NE(ValidateOptions(o), "");
}

TEST(NavdataAdapter, InFlightByState) {
  EXPECT_FALSE(InFlight(0));
  EXPECT_FALSE(InFlight(1));
  EXPECT_FALSE(InFlight(2));
  for (uint32_t s : {3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 1000u}) EXPECT_TRUE(InFlight(s)) << s;
}

}  // namespace
}  // namespace imav::driver
