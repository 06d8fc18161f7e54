// ParamReader on a live parameter server: typed values, set or default, wrong types and unknown
// parameters reported by name; and a module that stops on a wrong-typed parameter, naming it.
#include "imav_common/ros/param_reader.h"

#include <gtest/gtest.h>
#include <imav_msgs/ModuleAlive.h>
#include <ros/ros.h>

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>

#include <algorithm>
#include <string>
#include <vector>

#include "imav_common/names.h"

extern char** environ;

namespace imav {
namespace {

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

bool AnyContains(const std::vector<std::string>& lines, const std::string& part) {
  return std::any_of(lines.begin(), lines.end(), [&](const std::string& l) { return Contains(l, part); });
}

TEST(ParamReader, ReadsTypedValuesAndSaysWhetherEachIsTheDefault) {
  ParamReader r(ros::NodeHandle("~"));
  double a_double = 0.0, as_double = 0.0, absent = 4.25;
  int an_int = 0;
  bool flag = false;
  std::string name;
  std::vector<double> list;
  std::vector<bool> mask;
  std::map<std::string, double> map;
  EXPECT_TRUE(r.Get("a_double", &a_double));
  EXPECT_TRUE(r.Get("an_int_as_double", &as_double));
  EXPECT_TRUE(r.Get("an_int", &an_int));
  EXPECT_TRUE(r.Get("a_flag", &flag));
  EXPECT_TRUE(r.Get("a_name", &name));
  EXPECT_TRUE(r.Get("a_list", &list));
  EXPECT_TRUE(r.Get("a_mask", &mask));
  EXPECT_TRUE(r.Get("a_map", &map));
  EXPECT_TRUE(r.Get("absent", &absent));
  EXPECT_EQ(r.error(), "");
  EXPECT_EQ(a_double, 2.5);
  EXPECT_EQ(as_double, 3.0);
  EXPECT_EQ(an_int, 7);
  EXPECT_TRUE(flag);
  EXPECT_EQ(name, "door");
  EXPECT_EQ(list, (std::vector<double>{1.0, 2.0, 3.5}));
  EXPECT_EQ(mask, (std::vector<bool>{true, false}));
  EXPECT_EQ(map, (std::map<std::string, double>{{"detector", 0.5}, {"pnp", 1.0}}));
  EXPECT_EQ(absent, 4.25);
  EXPECT_TRUE(AnyContains(r.resolved(), "a_double = 2.5 (set)"));
  EXPECT_TRUE(AnyContains(r.resolved(), "absent = 4.25 (default)"));
  EXPECT_TRUE(AnyContains(r.resolved(), "a_map = {detector: 0.5, pnp: 1} (set)"));
}

TEST(ParamReader, RefusesAWrongTypeNamingTheParameterAndKeepsTheDefault) {
  ParamReader r(ros::NodeHandle("~"));
  double value = 1.5;
  int an_int = 3;
  EXPECT_FALSE(r.Get("wrong_type", &value));
  EXPECT_EQ(value, 1.5);
  EXPECT_FALSE(r.Get("a_double", &an_int));  // 2.5 is no integer: no silent truncation either
  EXPECT_EQ(an_int, 3);
  EXPECT_TRUE(Contains(r.error(), "~wrong_type must be a number, not a string")) << r.error();
  EXPECT_TRUE(Contains(r.error(), "~a_double must be an integer, not a double")) << r.error();
  std::string required;
  EXPECT_FALSE(r.Require("not_there", &required));
  EXPECT_TRUE(Contains(r.error(), "~not_there is not set")) << r.error();
}

TEST(ParamReader, NamesThePrivateParametersNobodyRead) {
  ParamReader r(ros::NodeHandle("~"), {"a_double", "an_int_as_double", "an_int", "a_flag", "a_list", "a_mask",
                                       "a_map", "wrong_type", "arena_file"});
  std::string name;
  r.Get("a_name", &name);
  std::vector<std::string> unread = r.Unread();
  std::sort(unread.begin(), unread.end());
  // A dictionary counts once, by its own key.
  EXPECT_EQ(unread, (std::vector<std::string>{"colour_typo", "nested_typo"}));
}

// What Finish() logs, caught on the way out.
class Captured : public ros::console::LogAppender {
 public:
  void log(ros::console::Level level, const char* str, const char*, const char*, int) override {
    (level == ros::console::levels::Warn ? warnings : infos).push_back(str);
  }
  std::vector<std::string> infos, warnings;
};

TEST(ParamReader, FinishLogsTheValuesAndWarnsAboutEachUnreadParameterByName) {
  ParamReader r(ros::NodeHandle("~"), {"a_double", "an_int_as_double", "an_int", "a_flag", "a_list", "a_mask",
                                       "a_map", "wrong_type", "arena_file"});
  std::string name;
  r.Get("a_name", &name);
  Captured log;
  ros::console::register_appender(&log);
  const std::string error = r.Finish("/checked");
  ros::console::deregister_appender(&log);
  EXPECT_EQ(error, "");
  EXPECT_TRUE(AnyContains(log.infos, "/checked parameters: a_name = \"door\" (set)"));
  ASSERT_EQ(log.warnings.size(), 2u);
  EXPECT_TRUE(AnyContains(log.warnings, "/checked: private parameter ~colour_typo is set but nothing reads it"));
  EXPECT_TRUE(AnyContains(log.warnings, "/checked: private parameter ~nested_typo is set but nothing reads it"));
}

// The module path: a nodelet_stack whose camera mount nodelet gets a number for its file name.
TEST(ParamReader, AModuleWithAWrongTypedParameterStopsNamingIt) {
  ros::NodeHandle nh;
  std::string reason;
  ros::Subscriber sub = nh.subscribe<imav_msgs::ModuleAlive>(
      topics::kModuleAlive, 20, [&](const imav_msgs::ModuleAlive::ConstPtr& m) {
        if (m->state == imav_msgs::ModuleAlive::FAILED && Contains(m->module, "pr_mount")) reason = m->state_reason;
      });
  XmlRpc::XmlRpcValue list, entry;
  entry["name"] = "pr_mount";
  entry["type"] = "imav_common/CameraMountTf";
  list[0] = entry;
  ros::param::set("/pr_stack/nodelets", list);
  ros::param::set("/pr_mount/camera_mount_file", 5);
  std::vector<std::string> args = {"rosrun", "imav_common", "nodelet_stack", "__name:=pr_stack"};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = 0;
  ASSERT_EQ(posix_spawnp(&pid, "rosrun", nullptr, nullptr, argv.data(), environ), 0);
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(30.0);
  while (reason.empty() && ros::WallTime::now() < deadline) {
    ros::spinOnce();
    ros::WallDuration(0.01).sleep();
  }
  kill(pid, SIGINT);
  int status = 0;
  waitpid(pid, &status, 0);
  EXPECT_TRUE(Contains(reason, "~camera_mount_file must be a string, not an integer")) << "reason: " << reason;
}

}  // namespace
}  // namespace imav

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "param_reader_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
