// The driver's message: our ardrone_autonomy/Navdata has the driver's md5sum, and the workspace
// builds ours only where the driver's own package is absent (cmake/driver_messages.cmake), tested
// on a real catkin configure of a small workspace with and without a fake driver package.
#include <ardrone_autonomy/Navdata.h>
#include <ros/message_traits.h>

#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace fs = std::filesystem;

namespace {

// The md5sum of ardrone_autonomy/Navdata as the driver's release 1.4.1 defines it (genmsg on its
// msg/Navdata.msg): what a running driver announces on ardrone/navdata.
constexpr const char* kDriverNavdataMd5 = "e1169f766234363125ac62c9a3f87eeb";

TEST(DriverMessages, NavdataMatchesTheDriversMd5sum) {
  EXPECT_STREQ(ros::message_traits::DataType<ardrone_autonomy::Navdata>::value(), "ardrone_autonomy/Navdata");
  EXPECT_STREQ(ros::message_traits::MD5Sum<ardrone_autonomy::Navdata>::value(), kDriverNavdataMd5);
}

std::string RunCommand(const std::string& command, int* status) {
  std::string out;
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return "popen failed";
  std::array<char, 4096> buffer;
  while (fgets(buffer.data(), buffer.size(), pipe)) out += buffer.data();
  *status = pclose(pipe);
  return out;
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

class WorkspaceTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("imav_driver_messages_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    // The workspace's top level and our message package, as they are in the repository.
    fs::create_directories(root_ / "ws/src");
    fs::copy_file(fs::path(IMAV_SOURCE_ROOT) / "CMakeLists.txt", root_ / "ws/CMakeLists.txt");
    fs::create_directories(root_ / "ws/cmake");
    fs::copy_file(fs::path(IMAV_SOURCE_ROOT) / "cmake/driver_messages.cmake", root_ / "ws/cmake/driver_messages.cmake");
    fs::copy(fs::path(IMAV_SOURCE_ROOT) / "src/ardrone_autonomy", root_ / "ws/src/ardrone_autonomy",
             fs::copy_options::recursive);
  }
  void TearDown() override { fs::remove_all(root_); }

  // Configures the small workspace with `env` before cmake; returns cmake's output.
  std::string Configure(const std::string& env, int* status) {
    const fs::path build = root_ / "build";
    fs::remove_all(build);
    return RunCommand("cd " + root_.string() + " && env -u ROS_PACKAGE_PATH CMAKE_PREFIX_PATH=/usr " + env +
                   " cmake -S ws -B build -DCATKIN_ENABLE_TESTING=OFF",
               status);
  }

  fs::path root_;
};

TEST_F(WorkspaceTest, OursIsBuiltWhereTheDriverIsAbsent) {
  int status = 0;
  const std::string out = Configure("", &status);
  ASSERT_EQ(status, 0) << out;
  EXPECT_NE(out.find("the driver is absent; building our message package"), std::string::npos) << out;
  EXPECT_NE(out.find("~~  - ardrone_autonomy"), std::string::npos) << out;  // catkin traverses it
}

TEST_F(WorkspaceTest, OursStepsAsideForTheDriverOnRosPackagePath) {
  Write(root_ / "other/ardrone_autonomy/package.xml",
        "<package format=\"2\">\n  <name>ardrone_autonomy</name>\n  <version>1.4.1</version>\n</package>\n");
  int status = 0;
  const std::string out = Configure("ROS_PACKAGE_PATH=" + (root_ / "other").string(), &status);
  EXPECT_NE(out.find("the driver's own package at " + fs::canonical(root_ / "other/ardrone_autonomy").string()),
            std::string::npos)
      << out;
  EXPECT_EQ(out.find("~~  - ardrone_autonomy"), std::string::npos) << out;  // not traversed
  EXPECT_NE(out.find("CATKIN_BLACKLIST_PACKAGES: ardrone_autonomy"), std::string::npos) << out;
  EXPECT_EQ(status, 0) << out;
}

TEST_F(WorkspaceTest, OursStepsAsideForAnInstalledDriver) {
  Write(root_ / "prefix/share/ardrone_autonomy/package.xml",
        "<package format=\"2\"><name>ardrone_autonomy</name><version>1.4.1</version></package>\n");
  int status = 0;
  const std::string out = Configure("CMAKE_PREFIX_PATH=" + (root_ / "prefix").string() + ":/usr", &status);
  EXPECT_NE(out.find("the driver's own package at"), std::string::npos) << out;
  EXPECT_EQ(out.find("~~  - ardrone_autonomy"), std::string::npos) << out;
}

TEST_F(WorkspaceTest, TheDriverInTheSameSourceSpaceIsAClearError) {
  Write(root_ / "ws/src/driver/ardrone_autonomy/package.xml",
        "<package format=\"2\"><name>ardrone_autonomy</name><version>1.4.1</version></package>\n");
  int status = 0;
  const std::string out = Configure("", &status);
  EXPECT_NE(status, 0) << out;
  EXPECT_NE(out.find("is in this source space"), std::string::npos) << out;
}

}  // namespace
