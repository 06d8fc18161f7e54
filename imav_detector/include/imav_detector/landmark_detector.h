// The door and window detector: the paper's colour filter and frame-structure test on a coarse
// image, then subpixel corners at full resolution. ROS-free; one instance per camera, not
// thread-safe (it owns the reused workspace).
//
// Whole frames: a blob clear of the image border whose outline is a quadrilateral with a band
// round an opening. Partial frames (cut by the border, or partly hidden): the blob must still show
// the band round an opening; each outer corner whose two sides both have measured edge points near
// it and that lies in the image is reported with corner_valid, the others are not. The frame's id
// is its colour; a corner's place (TL TR BR BL) is that of the refined quadrilateral.
#pragma once

#include <string>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_detector/colour_filter.h"
#include "imav_detector/detector_options.h"
#include "imav_detector/edge_refiner.h"
#include "imav_detector/frame_detection.h"
#include "imav_detector/opponent_colour.h"

namespace imav::detector {

class LandmarkDetector {
 public:
  // Throws std::invalid_argument when the options or the camera are unusable.
  LandmarkDetector(const DetectorOptions& options, const CameraModel& camera);

  // Detects in `rgb` (CV_8UC3, RGB order, the camera's size). At most one door and one window.
  // False with a reason in `error` for an image it cannot use (then `out` is empty).
  bool Detect(const cv::Mat& rgb, std::vector<FrameDetection>* out, std::string* error);

  const DetectorOptions& options() const { return options_; }
  const CameraModel& camera() const { return camera_; }

 private:
  bool DetectColour(const cv::Mat& rgb, Colour colour, FrameDetection* best);
  bool WholeFrame(const cv::Mat& rgb, const ColourCandidate& c, FrameDetection* d);

  DetectorOptions options_;
  CameraModel camera_;
  int scale_ = 2;
  double px_scale_ = 1.0;  // image width / 640
  LinearLut lut_;
  // Workspace, reused from frame to frame.
  CoarseMaps maps_;
  ColourWorkspace colour_ws_;
  RefineWorkspace refine_ws_;
  std::vector<ColourCandidate> candidates_;
};

}  // namespace imav::detector
