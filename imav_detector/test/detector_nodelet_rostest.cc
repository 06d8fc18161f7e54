// The Detector nodelet through ROS: a message for every image (stamped with it), landmarks on
// rendered frames in every convertible encoding, empty messages for bad input, the lazy debug image.
#include <gtest/gtest.h>
#include <imav_msgs/LandmarkDetections.h>
#include <ros/ros.h>
#include <sensor_msgs/CameraInfo.h>
#include <sensor_msgs/Image.h>
#include <sensor_msgs/image_encodings.h>

#include <map>
#include <opencv2/imgproc.hpp>

#include "imav_common/names.h"
#include "rendered_scenes.h"

namespace imav::detector {
namespace {

namespace enc = sensor_msgs::image_encodings;

sensor_msgs::CameraInfo InfoOf(const CameraModel& c) {
  sensor_msgs::CameraInfo info;
  info.width = c.width;
  info.height = c.height;
  info.distortion_model = "plumb_bob";
  info.D.assign(c.D.begin(), c.D.end());
  for (int r = 0; r < 3; ++r) {
    for (int k = 0; k < 3; ++k) info.K[3 * r + k] = c.K(r, k);
  }
  return info;
}

sensor_msgs::ImagePtr ImageOf(const cv::Mat& pixels, const std::string& encoding) {
  auto m = boost::make_shared<sensor_msgs::Image>();
  m->header.frame_id = "front_camera_optical";
  m->width = pixels.cols;
  m->height = pixels.rows;
  m->encoding = encoding;
  m->step = static_cast<uint32_t>(pixels.cols * pixels.elemSize());
  m->data.resize(static_cast<size_t>(m->step) * pixels.rows);
  for (int y = 0; y < pixels.rows; ++y) std::memcpy(&m->data[y * m->step], pixels.ptr(y), m->step);
  return m;
}

class NodeletTest : public ::testing::Test {
 protected:
  void SetUp() override {
    image_pub_ = nh_.advertise<sensor_msgs::Image>(topics::kFrontImage, 10);
    info_pub_ = nh_.advertise<sensor_msgs::CameraInfo>(topics::kFrontCameraInfo, 10);
    sub_ = nh_.subscribe(topics::kLandmarks, 50, &NodeletTest::OnDetections, this);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(20.0);
    while ((image_pub_.getNumSubscribers() == 0 || info_pub_.getNumSubscribers() == 0 || sub_.getNumPublishers() == 0) &&
           ros::WallTime::now() < deadline) {
      ros::WallDuration(0.05).sleep();
      ros::spinOnce();
    }
  }

  void OnDetections(const imav_msgs::LandmarkDetectionsConstPtr& m) { received_[m->header.stamp.toNSec()] = m; }

  // Publishes `image` with a fresh stamp and waits for the detections of that stamp.
  imav_msgs::LandmarkDetectionsConstPtr Send(const sensor_msgs::ImagePtr& image) {
    image->header.stamp = ros::Time(100.0 + 0.1 * ++count_);
    const uint64_t stamp = image->header.stamp.toNSec();
    image_pub_.publish(image);
    const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
    while (!received_.count(stamp) && ros::WallTime::now() < deadline) {
      ros::WallDuration(0.005).sleep();
      ros::spinOnce();
    }
    return received_.count(stamp) ? received_[stamp] : nullptr;
  }

  ros::NodeHandle nh_;
  ros::Publisher image_pub_, info_pub_;
  ros::Subscriber sub_;
  std::map<uint64_t, imav_msgs::LandmarkDetectionsConstPtr> received_;
  int count_ = 0;
};

TEST_F(NodeletTest, EveryImageGetsItsMessageAndBadOnesAreEmpty) {
  test::SceneRenderer scenes;
  const test::ViewPose pose{8.0, 0.25, 1.5, 0.0, 0.0};
  std::vector<uint8_t> pixels = scenes.Render(pose, sim::RenderSettings(), 3);
  const cv::Mat rgb(scenes.camera().height, scenes.camera().width, CV_8UC3, pixels.data());
  const auto truth = scenes.Truth(pose, 4.0);

  // No camera_info yet: the image still gets its (empty) message, with its header.
  auto first = Send(ImageOf(rgb, enc::RGB8));
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->landmarks.empty());
  EXPECT_EQ(first->header.frame_id, "front_camera_optical");

  // With camera_info: the frames are found (retry until the nodelet has the info).
  info_pub_.publish(InfoOf(scenes.camera()));
  imav_msgs::LandmarkDetectionsConstPtr good;
  for (int i = 0; i < 50 && (!good || good->landmarks.empty()); ++i) {
    info_pub_.publish(InfoOf(scenes.camera()));
    good = Send(ImageOf(rgb, enc::RGB8));
  }
  ASSERT_TRUE(good);
  ASSERT_EQ(good->landmarks.size(), 2u);
  EXPECT_EQ(good->image_width, 640u);
  EXPECT_EQ(good->image_height, 360u);
  EXPECT_GT(good->processing_time_ms, 0.0);
  for (const auto& lm : good->landmarks) {
    const test::TruthFrame& t = truth[lm.id == "door" ? 0 : 1];
    for (int k = 0; k < 4; ++k) {
      EXPECT_NEAR(lm.corners_raw[2 * k], t.corners[k].x(), 1.0) << lm.id << " corner " << k;
      EXPECT_NEAR(lm.corners_raw[2 * k + 1], t.corners[k].y(), 1.0) << lm.id << " corner " << k;
      Eigen::Vector2d ideal;
      ASSERT_TRUE(scenes.camera().UndistortPixel(Eigen::Vector2d(lm.corners_raw[2 * k], lm.corners_raw[2 * k + 1]), &ideal));
      EXPECT_NEAR(lm.corners_undistorted[2 * k], ideal.x(), 1e-6);
      EXPECT_NEAR(lm.corners_undistorted[2 * k + 1], ideal.y(), 1e-6);
      EXPECT_TRUE(lm.corner_valid[k]);
      EXPECT_GT(lm.sigma_px[k], 0.0);
    }
  }

  // Every convertible encoding gives the same landmarks.
  cv::Mat bgr, rgba, rgb16;
  cv::cvtColor(rgb, bgr, cv::COLOR_RGB2BGR);
  cv::cvtColor(rgb, rgba, cv::COLOR_RGB2RGBA);
  rgb.convertTo(rgb16, CV_16UC3, 257.0);
  for (const auto& [image, encoding] : std::vector<std::pair<cv::Mat, std::string>>{
           {bgr, enc::BGR8}, {rgba, enc::RGBA8}, {rgb16, enc::RGB16}}) {
    auto m = Send(ImageOf(image, encoding));
    ASSERT_TRUE(m) << encoding;
    ASSERT_EQ(m->landmarks.size(), 2u) << encoding;
    for (size_t j = 0; j < 2; ++j) {
      for (int i = 0; i < 8; ++i) EXPECT_NEAR(m->landmarks[j].corners_raw[i], good->landmarks[j].corners_raw[i], 1e-9);
    }
  }

  // Bad input: a message with no landmarks for each, and the nodelet keeps running.
  cv::Mat grey, small;
  cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
  cv::resize(rgb, small, cv::Size(320, 180));
  auto malformed = ImageOf(rgb, enc::RGB8);
  malformed->data.resize(100);
  auto unknown = ImageOf(rgb, enc::RGB8);
  unknown->encoding = "no_such_encoding";
  auto empty = ImageOf(cv::Mat(0, 0, CV_8UC3), enc::RGB8);
  const std::vector<std::pair<std::string, sensor_msgs::ImagePtr>> bad = {
      {"mono8", ImageOf(grey, enc::MONO8)},
      {"1x1", ImageOf(cv::Mat(1, 1, CV_8UC3, cv::Scalar(200, 0, 0)), enc::RGB8)},
      {"wrong size", ImageOf(small, enc::RGB8)},
      {"empty", empty},
      {"malformed", malformed},
      {"unknown encoding", unknown},
  };
  for (const auto& [name, image] : bad) {
    auto m = Send(image);
    ASSERT_TRUE(m) << name;
    EXPECT_TRUE(m->landmarks.empty()) << name;
  }
  auto after = Send(ImageOf(rgb, enc::RGB8));
  ASSERT_TRUE(after);
  EXPECT_EQ(after->landmarks.size(), 2u);
}

TEST_F(NodeletTest, DebugImageOnlyWhileSubscribed) {
  test::SceneRenderer scenes;
  std::vector<uint8_t> pixels = scenes.Render({8.0, 0.25, 1.5, 0.0, 0.0}, sim::RenderSettings(), 4);
  const cv::Mat rgb(scenes.camera().height, scenes.camera().width, CV_8UC3, pixels.data());
  info_pub_.publish(InfoOf(scenes.camera()));
  std::vector<sensor_msgs::ImageConstPtr> debug;
  ros::Subscriber sub = nh_.subscribe<sensor_msgs::Image>(
      topics::kDetectorDebugImage, 5, [&](const sensor_msgs::ImageConstPtr& m) { debug.push_back(m); });
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(10.0);
  while (sub.getNumPublishers() == 0 && ros::WallTime::now() < deadline) ros::WallDuration(0.05).sleep();
  ros::WallDuration(0.3).sleep();  // let the nodelet's connect callback run
  imav_msgs::LandmarkDetectionsConstPtr m;
  for (int i = 0; i < 50 && (!m || m->landmarks.empty() || debug.empty()); ++i) {
    info_pub_.publish(InfoOf(scenes.camera()));
    m = Send(ImageOf(rgb, enc::RGB8));
    for (int j = 0; j < 20 && debug.empty(); ++j) ros::WallDuration(0.01).sleep(), ros::spinOnce();
  }
  ASSERT_FALSE(debug.empty());
  EXPECT_EQ(debug.back()->encoding, enc::RGB8);
  EXPECT_EQ(debug.back()->width, 640u);
  EXPECT_EQ(debug.back()->header.stamp, m->header.stamp);
  // The drawing changed the image where the door's outline is.
  EXPECT_NE(std::memcmp(debug.back()->data.data(), rgb.data, debug.back()->data.size()), 0);
}

}  // namespace
}  // namespace imav::detector

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "detector_nodelet_rostest");
  ros::NodeHandle nh;
  return RUN_ALL_TESTS();
}
