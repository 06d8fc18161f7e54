#include "imav_detector/landmark_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imav::detector {
namespace {

constexpr size_t kMaxCandidates = 4;  // per colour: the arena has one frame of each

}  // namespace

LandmarkDetector::LandmarkDetector(const DetectorOptions& options, const CameraModel& camera)
    : options_(options), camera_(camera) {
  const std::string bad = options.Validate();
  if (!bad.empty()) throw std::invalid_argument("detector options: " + bad);
  if (camera.width < 16 || camera.height < 16) {
    throw std::invalid_argument("camera: image size " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height) + " is too small to detect frames in");
  }
  candidates_.reserve(kMaxCandidates);
}

bool LandmarkDetector::Detect(const cv::Mat& rgb, std::vector<FrameDetection>* out, std::string* error) {
  out->clear();
  if (rgb.empty()) {
    *error = "empty image";
    return false;
  }
  if (rgb.type() != CV_8UC3) {
    *error = "image must be 8-bit, 3-channel RGB (OpenCV type " + std::to_string(rgb.type()) + " given)";
    return false;
  }
  if (rgb.cols != camera_.width || rgb.rows != camera_.height) {
    *error = "image is " + std::to_string(rgb.cols) + "x" + std::to_string(rgb.rows) + " but the camera model is " +
             std::to_string(camera_.width) + "x" + std::to_string(camera_.height);
    return false;
  }
  ComputeCoarseMaps(rgb, options_, &maps_);
  for (const Colour colour : {kRed, kBlue}) {
    FrameDetection d;
    if (DetectColour(rgb, colour, &d)) out->push_back(d);
  }
  return true;
}

bool LandmarkDetector::DetectColour(const cv::Mat& rgb, Colour colour, FrameDetection* best) {
  const int s = options_.coarse_scale;
  FindColourCandidates(maps_.mask[colour], maps_.opponent[colour], options_, kMaxCandidates, &colour_ws_, &candidates_);
  bool found = false;
  for (const ColourCandidate& c : candidates_) {
    // Shape filter on the candidate's neighbourhood: both filters must agree on the outline.
    const int pad = 3 + options_.dilate_px;
    const cv::Rect roi(c.box.x - pad, c.box.y - pad, c.box.width + 2 * pad, c.box.height + 2 * pad);
    const double iou = ShapeAgreement(maps_.opponent[colour], roi, c.quad, options_, &shape_ws_);
    if (iou < options_.min_shape_iou) continue;
    Quad coarse_ideal;
    if (!UndistortedQuad(colour_ws_.contours[c.contour], s, camera_, options_.poly_epsilon_ratio, &refine_ws_,
                         &coarse_ideal)) {
      continue;
    }
    RefinedCorners r;
    // Refined corners may move from the coarse ones by the coarse grid's reach (about a bin and a
    // half, in undistorted pixels, where the lens stretches the image's rim), no farther.
    // An edge must step by a good part of the band's own level: sensor noise on the floor and in
    // the opening (beside the door's narrow bar ends) must not pass for one.
    const double contrast = std::max(options_.min_edge_contrast, options_.edge_contrast_ratio * c.band_level);
    if (!RefineCorners(rgb, colour, camera_, coarse_ideal, 3.0 * s + 4.0, contrast, options_, &refine_ws_, &r)) {
      continue;
    }
    // Score: outline agreement, edge support and line fit, each in [0, 1].
    const double score = iou * r.support / (1.0 + r.residual_px);
    if (found && score <= best->score) continue;
    found = true;
    best->id = colour == kRed ? kDoorId : kWindowId;
    best->score = score;
    best->corners_raw = r.raw;
    best->corners_undistorted = r.undistorted;
    best->sigma_px = r.sigma_px;
    best->corner_valid = {true, true, true, true};
  }
  return found;
}

}  // namespace imav::detector
