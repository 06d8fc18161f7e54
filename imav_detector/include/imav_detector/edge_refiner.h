// Subpixel corners. Edges are located on linear intensity (the tone curve undone), projected on
// the colour direction that separates the wall from the paint but not the paint from the opening:
// along that direction the band and the opening look alike, so an outer edge is a plain step
// whose half-way crossing is where the edge is, whatever the blur, and however thin the band.
// Each outer side's crossings (at full resolution, along its normal) are mapped to undistorted
// pixels (where the façade's straight edges are straight), fitted with a line, and adjacent lines
// intersected. Profiles are taken only where the blob's band is (so the door's missing bottom bar,
// or an occluder, gives no edge points), and a corner is valid only when both of its sides have
// edge points near it.
#pragma once

#include <Eigen/Core>
#include <array>
#include <opencv2/core.hpp>
#include <vector>

#include "imav_common/camera_model.h"
#include "imav_detector/colour_filter.h"
#include "imav_detector/detector_options.h"
#include "imav_detector/opponent_colour.h"
#include "imav_detector/quad.h"

namespace imav::detector {

// The frame's colours (linear RGB) and the projection edges are measured on.
struct FrameColours {
  Eigen::Vector3f paint{0, 0, 0}, opening{0, 0, 0}, wall{0, 0, 0};
  Eigen::Vector3f dir{0, 0, 0};
  float outside = 0, inside = 0;  // dir . wall, dir . paint (= dir . opening when they differ enough)
  bool separates_opening = false;  // dir is orthogonal to paint - opening
};

// dir . lin(rgb) at full resolution, computed for a pixel when first read (per frame).
class ProjectedImage {
 public:
  void Reset(const cv::Mat& rgb, const LinearLut* lut, const Eigen::Vector3f& dir);
  float Bilinear(double u, double v);

 private:
  float At(int u, int v);
  const cv::Mat* rgb_ = nullptr;
  const LinearLut* lut_ = nullptr;
  Eigen::Vector3f dir_{0, 0, 0};
  std::vector<float> value_;
  std::vector<uint32_t> stamp_;
  uint32_t current_ = 0;
  int w_ = 0, h_ = 0;
};

// The blob a frame came from, on the coarse grid, to keep profiles on its band.
struct BlobRef {
  const BlobRuns* blobs = nullptr;
  int label = 0;
  int scale = 1;
  bool Has(double u, double v) const;  // full-resolution pixel position in the blob
};

struct RefinedCorners {
  std::array<Eigen::Vector2d, 4> raw, undistorted;  // TL TR BR BL
  std::array<double, 4> sigma_px{};
  std::array<bool, 4> valid{};
  // Side k (corner k to corner k+1) had no band along its middle: measured at its bars' ends
  // (the door's bottom), or hidden by something in front of it.
  std::array<bool, 4> open_side{};
  double support = 0.0;      // mean fraction of a side's profiles that found the edge
  double residual_px = 0.0;  // RMS distance of the edge points to their lines (undistorted)
  double blur_px = 0.0;      // the edges' mean blur (sigma of a Gaussian step)
  const char* failure = "";  // why RefineCorners returned false
};

// One profile across a side: where it is and where its samples are in RefineWorkspace::samples.
struct Profile {
  double s = 0;                        // position along the side (undistorted px)
  Eigen::Vector2d q{0, 0};             // its point on the side, undistorted
  Eigen::Vector2d p{0, 0}, nd{0, 0};   // the same, raw, and the outward normal there (raw)
  double stretch = 1;                  // raw px per undistorted px along the normal
  size_t first = 0;
};

struct RefineWorkspace {
  std::vector<Eigen::Vector2d> points;  // edge points of one side, undistorted
  std::vector<double> along;            // their positions along the side
  std::vector<double> blur;
  std::vector<char> inlier;
  std::vector<cv::Point2f> outline, hull, poly;
  std::vector<cv::Point> coarse_hull;
  std::vector<Profile> profiles;
  std::vector<float> samples, contrast;
  float sign = 1.0f;
  ProjectedImage projected;
};

// The quadrilateral of a coarse colour outline (pixels binned by `scale`) in undistorted
// full-resolution pixels, TL TR BR BL: there the frame is a true quadrilateral, so its corners
// are found even where the lens bends its sides. False when no 4-gon fits.
bool UndistortedQuad(const std::vector<cv::Point>& coarse_outline, int scale, const CameraModel& camera,
                     double epsilon_ratio, RefineWorkspace* ws, Quad* ideal);

// The paint, the opening and the wall around coarse quadrilateral `q` (medians on the binned image).
FrameColours EstimateColours(const cv::Mat& binned, const BlobRuns& blobs, int label, const Quad& q, const LinearLut& lut,
                             const cv::Mat& chroma, int seed_chroma);

// Refines `coarse_ideal` (undistorted full-resolution pixels, TL TR BR BL) on `rgb`. `px_scale` is
// the image width / 640. False when a side has too little edge support, the lines do not meet in
// the image, or a corner moved farther than `max_shift_px` (undistorted).
bool RefineCorners(const cv::Mat& rgb, const LinearLut& lut, const FrameColours& colours, const BlobRef& blob,
                   const CameraModel& camera, const Quad& coarse_ideal, double max_shift_px, double px_scale,
                   const DetectorOptions& options, RefineWorkspace* ws, RefinedCorners* out);

}  // namespace imav::detector
