// The door and window detector: the paper's colour and shape filters on a coarse image, then
// subpixel corners at full resolution. ROS-free; one instance per camera, not thread-safe (it owns
// the reused workspace).
//
// Partial frames: a frame whose colour blob comes within border_margin_px of the image border is
// not reported at all (its outer corners cannot all be trusted, and the coarse quadrilateral of a
// cut frame is the image border's, not the frame's). Every reported corner is measured, so
// corner_valid is always all true.
#pragma once

#include <string>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_detector/colour_filter.h"
#include "imav_detector/detector_options.h"
#include "imav_detector/edge_refiner.h"
#include "imav_detector/frame_detection.h"
#include "imav_detector/opponent_colour.h"
#include "imav_detector/shape_filter.h"

namespace imav::detector {

class LandmarkDetector {
 public:
  // Throws std::invalid_argument when the options or the camera are unusable.
  LandmarkDetector(const DetectorOptions& options, const CameraModel& camera);

  // Detects in `rgb` (CV_8UC3, RGB order, the camera's size). At most one door and one window,
  // best score first. False with a reason in `error` for an image it cannot use (then `out` is empty).
  bool Detect(const cv::Mat& rgb, std::vector<FrameDetection>* out, std::string* error);

  const DetectorOptions& options() const { return options_; }
  const CameraModel& camera() const { return camera_; }

 private:
  bool DetectColour(const cv::Mat& rgb, Colour colour, FrameDetection* best);

  DetectorOptions options_;
  CameraModel camera_;
  // Workspace, reused from frame to frame.
  CoarseMaps maps_;
  ColourWorkspace colour_ws_;
  ShapeWorkspace shape_ws_;
  RefineWorkspace refine_ws_;
  std::vector<ColourCandidate> candidates_;
};

}  // namespace imav::detector
