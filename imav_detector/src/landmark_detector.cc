#include "imav_detector/landmark_detector.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace imav::detector {
namespace {

constexpr size_t kMaxCandidates = 6;  // per colour

}  // namespace

LandmarkDetector::LandmarkDetector(const DetectorOptions& options, const CameraModel& camera)
    : options_(options), camera_(camera), lut_(options.gamma) {
  const std::string bad = options.Validate();
  if (!bad.empty()) throw std::invalid_argument("detector options: " + bad);
  if (camera.width < 16 || camera.height < 16) {
    throw std::invalid_argument("camera: image size " + std::to_string(camera.width) + "x" +
                                std::to_string(camera.height) + " is too small to detect frames in");
  }
  scale_ = options.CoarseScaleFor(camera.width);
  px_scale_ = camera.width / 640.0;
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
  ComputeCoarseMaps(rgb, options_, scale_, &maps_);
  for (const Colour colour : {kRed, kBlue}) {
    FrameDetection d;
    if (DetectColour(rgb, colour, &d)) out->push_back(d);
  }
  return true;
}

bool LandmarkDetector::WholeFrame(const cv::Mat& rgb, const ColourCandidate& c, FrameDetection* d) {
  Quad coarse_ideal;
  if (!UndistortedQuad(c.outline, scale_, camera_, options_.poly_epsilon_ratio, &refine_ws_, &coarse_ideal)) return false;
  const int seed = static_cast<int>(std::ceil(options_.min_chroma_seed * 255.0));
  const FrameColours colours = EstimateColours(maps_.binned, colour_ws_.blobs, c.label, c.quad, lut_,
                                               maps_.chroma[c.colour], seed);
  const BlobRef blob{&colour_ws_.blobs, c.label, scale_};
  RefinedCorners r;
  // Refined corners may move from the coarse ones by the coarse grid's reach (a bin and a half, in
  // undistorted pixels, more where the lens stretches the image's rim), no farther.
  if (!RefineCorners(rgb, lut_, colours, blob, camera_, coarse_ideal, 3.0 * scale_ + 4.0 * px_scale_, px_scale_, options_,
                     &refine_ws_, &r)) {
    return false;
  }
  // Only the door has a side without a bar, its bottom (side 2, BR to BL; the roll stays within
  // ±45°). Any other side without a band is hidden or cut: where it meets its neighbours is not
  // where the frame's corners are, so those corners are not reported.
  for (int k = 0; k < 4; ++k) {
    if (r.open_side[k] && !(c.colour == kRed && k == 2)) r.valid[k] = r.valid[(k + 1) % 4] = false;
  }
  int valid = 0;
  for (int k = 0; k < 4; ++k) valid += r.valid[k];
  if (valid == 0) return false;
  d->id = c.colour == kRed ? kDoorId : kWindowId;
  d->colour = c.colour == kRed ? kRedName : kBlueName;
  d->score = r.support / (1.0 + r.residual_px);
  d->partial = valid < 4;
  d->corners_raw = r.raw;
  d->corners_undistorted = r.undistorted;
  d->sigma_px = r.sigma_px;
  d->corner_valid = r.valid;
  return true;
}

bool LandmarkDetector::DetectColour(const cv::Mat& rgb, Colour colour, FrameDetection* best) {
  const int margin = std::max(1, static_cast<int>(std::ceil(options_.border_margin_px * px_scale_ / scale_)));
  const double min_area = options_.min_blob_area_px * px_scale_ * px_scale_ / (scale_ * scale_);
  FindColourCandidates(maps_, colour, options_, margin, min_area, kMaxCandidates, &colour_ws_, &candidates_);
  bool found = false;
  for (const ColourCandidate& c : candidates_) {
    if (!c.frame_like) continue;
    FrameDetection d;
    if (!WholeFrame(rgb, c, &d)) continue;
    // A whole frame beats a partial one; then the better score.
    if (found && (d.partial > best->partial || (d.partial == best->partial && d.score <= best->score))) continue;
    *best = d;
    found = true;
  }
  return found;
}

}  // namespace imav::detector
