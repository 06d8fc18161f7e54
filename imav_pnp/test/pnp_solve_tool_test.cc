// The pnp_solve binary as a user runs it: --list-methods, an unknown method (exit 2), and a
// stream mixing good and malformed lines (one answer a line, in order, exit 0 at the end).
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>

#include "imav_common/so3.h"
#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

using nlohmann::json;

struct ToolRun {
  int exit_code = -1;
  std::vector<std::string> lines;
};

// Runs pnp_solve with `args`, feeding `input` on stdin from a file; captures stdout lines.
ToolRun RunTool(const std::string& args, const std::string& input) {
  const std::string in_path = testing::TempDir() + "pnp_solve_input.jsonl";
  std::ofstream(in_path) << input;
  const std::string command = std::string(PNP_SOLVE_PATH) + " " + args + " < " + in_path + " 2>/dev/null";
  ToolRun run;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return run;
  std::string current;
  for (int ch = fgetc(pipe); ch != EOF; ch = fgetc(pipe)) {
    if (ch == '\n') {
      run.lines.push_back(current);
      current.clear();
    } else {
      current.push_back(static_cast<char>(ch));
    }
  }
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

std::string CaseLine(const SyntheticCase& c, int id) {
  json j;
  j["id"] = id;
  const auto& K = c.problem.K;
  j["K"] = {K(0, 0), K(0, 1), K(0, 2), K(1, 0), K(1, 1), K(1, 2), K(2, 0), K(2, 1), K(2, 2)};
  for (const auto& X : c.problem.object_points) j["object_points"].push_back({X.x(), X.y(), X.z()});
  for (const auto& x : c.problem.image_points) j["image_points"].push_back({x.x(), x.y()});
  return j.dump();
}

TEST(PnpSolveTool, ListsEveryMethodOneALine) {
  const ToolRun run = RunTool("--list-methods", "");
  EXPECT_EQ(run.exit_code, 0);
  ASSERT_EQ(run.lines.size(), AllMethods().size());
  for (size_t k = 0; k < run.lines.size(); ++k) EXPECT_EQ(run.lines[k], MethodName(AllMethods()[k]));
}

TEST(PnpSolveTool, UnknownMethodOrBadArgumentsExitTwo) {
  EXPECT_EQ(RunTool("--method nosuch", "").exit_code, 2);
  EXPECT_EQ(RunTool("", "").exit_code, 2);
  EXPECT_EQ(RunTool("--method", "").exit_code, 2);
}

TEST(PnpSolveTool, AnswersEveryLineInOrderAndGoesOnAfterBadOnes) {
  std::mt19937_64 rng(61);
  const SyntheticCase a = PlanarTargetCase(6, 2.0, 8.0, Eigen::Vector3d(200, 0, 0), 0.0, rng);
  const SyntheticCase b = PlanarTargetCase(4, 1.0, 3.0, Eigen::Vector3d(0, 0, 0), 0.0, rng);
  json nan_case = json::parse(CaseLine(a, 4));
  std::string nan_line = nan_case.dump();
  nan_line.replace(nan_line.find("\"K\":[") + 5, 1, "NaN,");  // NaN is not JSON
  json short_case = json::parse(CaseLine(a, 5));
  for (int k = 0; k < 3; ++k) {
    short_case["object_points"].erase(0);
    short_case["image_points"].erase(0);
  }
  json mismatched = json::parse(CaseLine(a, 6));
  mismatched["image_points"].erase(0);
  json collinear = json::parse(CaseLine(a, 7));
  for (size_t k = 0; k < collinear["object_points"].size(); ++k) collinear["object_points"][k] = {0.1 * k, 0.0, 1.0};
  const std::string input = CaseLine(a, 1) + "\n" + "garbage {\n" + "\n" + CaseLine(b, 3) + "\n" + nan_line + "\n" +
                            short_case.dump() + "\n" + mismatched.dump() + "\n" + collinear.dump() + "\n" +
                            "{\"id\": 8}\n";
  for (Method m : AllMethods()) {
    const ToolRun run = RunTool("--method " + MethodName(m), input);
    EXPECT_EQ(run.exit_code, 0) << MethodName(m);
    ASSERT_EQ(run.lines.size(), 8u) << MethodName(m) << ": one answer per non-blank line";
    std::vector<json> out;
    for (const auto& l : run.lines) out.push_back(json::parse(l));
    EXPECT_EQ(out[0]["id"], 1);
    EXPECT_TRUE(out[1]["id"].is_null());
    EXPECT_FALSE(out[1]["ok"].get<bool>());
    EXPECT_EQ(out[2]["id"], 3);
    for (int k = 3; k < 8; ++k) {
      EXPECT_FALSE(out[k]["ok"].get<bool>()) << MethodName(m) << " line " << k;
      EXPECT_FALSE(out[k]["error"].get<std::string>().empty());
    }
    EXPECT_NE(out[4]["error"].get<std::string>().find("fewer than 4"), std::string::npos);
    EXPECT_NE(out[5]["error"].get<std::string>().find("counts differ"), std::string::npos);
    EXPECT_NE(out[6]["error"].get<std::string>().find("collinear"), std::string::npos);
    EXPECT_NE(out[7]["error"].get<std::string>().find("missing key"), std::string::npos);
    EXPECT_EQ(out[7]["id"], 8);
    if (m == Method::kEpnp) continue;  // coplanar points: not exact by design
    for (int k : {0, 2}) {
      ASSERT_TRUE(out[k]["ok"].get<bool>()) << MethodName(m) << ": " << out[k].dump();
      const SyntheticCase& c = k == 0 ? a : b;
      const auto R = out[k]["R"].get<std::vector<double>>();
      const Eigen::Matrix3d R_out = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(R.data());
      EXPECT_LT(RotationAngle(R_out, c.R), 1e-6) << MethodName(m);
      EXPECT_EQ(out[k]["cov"].size(), 36u);
    }
  }
}

}  // namespace
}  // namespace imav::pnp
