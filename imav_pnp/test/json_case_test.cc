// pnp_solve's line format: good cases round-trip, and every malformed line gives ok:false with a
// message naming the problem, keeping the id when it can be read.
#include "imav_pnp/json_case.h"

#include <gtest/gtest.h>

#include "imav_common/so3.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

using nlohmann::json;

json CaseJson(const SyntheticCase& c, const json& id) {
  json j;
  j["id"] = id;
  const auto& K = c.problem.K;
  j["K"] = {K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), K(2, 0), K(2, 1), K(2, 2)};
  j["object_points"] = json::array();
  j["image_points"] = json::array();
  for (const auto& X : c.problem.object_points) j["object_points"].push_back({X.x(), X.y(), X.z()});
  for (const auto& x : c.problem.image_points) j["image_points"].push_back({x.x(), x.y()});
  return j;
}

SyntheticCase Case() {
  std::mt19937_64 rng(51);
  return PlanarTargetCase(5, 1.5, 4.0, Eigen::Vector3d(100, 0, 0), 0.0, rng);
}

json Solve(const std::string& line, Method m = Method::kRefined) { return json::parse(SolveLine(m, line)); }

TEST(JsonCase, AGoodCaseRoundTrips) {
  const SyntheticCase c = Case();
  json in = CaseJson(c, {{"run", 3}});
  in["dist"] = {0.0, 0.0, 0.0, 0.0, 0.0};
  in["sigma_px"] = 0.5;
  const json out = Solve(in.dump());
  ASSERT_TRUE(out["ok"].get<bool>()) << out.dump();
  EXPECT_EQ(out["id"], in["id"]);
  const auto R = out["R"].get<std::vector<double>>();
  const auto t = out["t"].get<std::vector<double>>();
  ASSERT_EQ(R.size(), 9u);
  ASSERT_EQ(out["cov"].size(), 36u);
  const Eigen::Matrix3d R_out = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
  EXPECT_LT(RotationAngle(R_out, c.R), 1e-8);
  EXPECT_LT((Eigen::Vector3d(t[0], t[1], t[2]) - c.t).norm(), 1e-6);
  EXPECT_GE(out["time_us"].get<double>(), 0.0);
  EXPECT_LT(out["reproj_rms_px"].get<double>(), 1e-6);
}

TEST(JsonCase, MalformedLinesGiveOkFalseWithAReason) {
  const SyntheticCase c = Case();
  const json good = CaseJson(c, 7);
  struct Bad {
    std::string line, reason;
  };
  std::vector<Bad> bad = {
      {"this is not json", "not valid JSON"},
      {"[1, 2, 3]", "JSON object"},
      {"{\"id\": 7, \"K\": [1, 0, 0, 0, 1, 0, 0, 0, NaN]}", "not valid JSON"},
  };
  auto with = [&](const std::function<void(json&)>& edit) {
    json j = good;
    edit(j);
    return j.dump();
  };
  bad.push_back({with([](json& j) { j.erase("K"); }), "missing key 'K'"});
  bad.push_back({with([](json& j) { j.erase("image_points"); }), "missing key 'image_points'"});
  bad.push_back({with([](json& j) { j["K"] = {1, 2, 3}; }), "'K' must be a list of 9 numbers"});
  bad.push_back({with([](json& j) { j["K"][4] = "x"; }), "numbers only"});
  bad.push_back({with([](json& j) { j["object_points"][1] = {1.0, 2.0}; }), "object_points[1]"});
  bad.push_back({with([](json& j) { j["image_points"].erase(j["image_points"].begin()); }), "counts differ"});
  bad.push_back({with([](json& j) {
                   j["object_points"].erase(j["object_points"].begin());
                   j["image_points"].erase(j["image_points"].begin());
                   j["object_points"].erase(j["object_points"].begin());
                   j["image_points"].erase(j["image_points"].begin());
                 }),
                 "fewer than 4 points"});
  bad.push_back({with([](json& j) {
                   for (size_t k = 0; k < j["object_points"].size(); ++k) j["object_points"][k] = {1.0 * k, 2.0 * k, 0.5};
                 }),
                 "collinear"});
  bad.push_back({with([](json& j) { j["sigma_px"] = -1.0; }), "'sigma_px' must be a positive number"});
  bad.push_back({with([](json& j) { j["dist"] = {0, 0, 0, 0, 0, 0, 0}; }), "at most 5"});
  bad.push_back({with([](json& j) { j["K"][0] = 0.0; }), "focal lengths"});
  for (const Bad& b : bad) {
    for (Method m : AllMethods()) {
      const json out = Solve(b.line, m);
      EXPECT_FALSE(out["ok"].get<bool>()) << b.line;
      const std::string error = out["error"].get<std::string>();
      EXPECT_NE(error.find(b.reason), std::string::npos) << "'" << error << "' should mention '" << b.reason << "'";
      const bool readable_id = b.line.find("\"id\":7") != std::string::npos;  // the edited good cases
      EXPECT_EQ(out["id"], readable_id ? json(7) : json(nullptr)) << b.line;
    }
  }
}

}  // namespace
}  // namespace imav::pnp
