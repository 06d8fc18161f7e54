// One interface for every PnP method of the stack.
//
// Convention: x_cam = R X_obj + t (X_obj in the object/world frame, x_cam in the camera's optical
// frame: z forward, x right, y down); the camera centre is C = -R^T t.
//
// Covariance: 6 x 6, first order, sigma^2 (J^T J)^-1 of the pixel residuals at the returned pose
// (docs/background/pnp.md). Parameters, in this order: the rotation vector w of a LEFT
// perturbation, R = Exp(w) R0 (radians), then the translation t (metres). With per-point sigmas
// the residuals are whitened by them; without, one sigma is estimated from the residuals,
// sigma^2 = |r|^2 / (2n - 6). A prior (if given) adds its information. For methods other than
// `refined` this is the covariance a maximum-likelihood estimate would have at that pose, not the
// method's own (larger) error.
//
// Reprojection RMS: sqrt(sum_j |u_j - proj(x_j)|^2 / n) in pixels of the input image (distortion
// applied), i.e. the RMS distance per point (OpenCV's reprojectionError is this / sqrt(2)).
#pragma once

#include <Eigen/Core>
#include <array>
#include <optional>
#include <string>
#include <vector>

namespace imav::pnp {

using Matrix6d = Eigen::Matrix<double, 6, 6>;

enum class Method { kIterative, kEpnp, kRpnp, kIppe, kSqpnp, kRefined };

const std::vector<Method>& AllMethods();
std::string MethodName(Method m);
// False when name is none of MethodName(AllMethods()).
bool ParseMethod(const std::string& name, Method* m);

// A Gaussian prior on the pose, in the same convention and parameters as the covariance:
// rotation error Log(R R_prior^T), then t - t_prior. Resolves the planar two-fold ambiguity
// (IMU attitude, previous estimate). Without a translation prior only the rotation block of
// `covariance` is used.
struct PosePrior {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  bool has_translation = false;
  Matrix6d covariance = Matrix6d::Identity();
};

struct PnpProblem {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();  // fx, skew, cx / 0, fy, cy / 0, 0, 1
  std::array<double, 5> dist{};                     // plumb_bob: k1, k2, p1, p2, k3
  std::vector<Eigen::Vector3d> object_points;       // object (world) frame, metres
  std::vector<Eigen::Vector2d> image_points;        // pixels of the image as received (distorted)
  std::vector<double> sigma_px;                     // empty, or one-sigma of each image point
  std::optional<PosePrior> prior;
};

struct PnpOptions {
  double max_reproj_rms_px = 10.0;  // above it the result is not ok
  double min_depth_m = 1e-3;        // cheirality: every point at least this far in front
  int max_refine_iterations = 50;   // `refined` only
  double coplanar_tolerance = 1e-6;  // out-of-plane RMS / in-plane RMS below it: coplanar (ippe)
  // Without per-point sigmas, the sigma estimated from the residuals is at least this, so a
  // noise-free fit does not claim a zero covariance.
  double min_estimated_sigma_px = 0.05;
};

struct PosePair {
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double reproj_rms_px = 0.0;
};

struct PnpResult {
  Method method = Method::kIterative;
  bool ok = false;
  std::string status = "not solved";  // "ok" or the reason it is not
  int num_points = 0;
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  double reproj_rms_px = 0.0;
  Matrix6d covariance = Matrix6d::Zero();  // valid when ok
  double sigma_px = 0.0;                   // the sigma behind the covariance (RMS of the inputs' or estimated)
  double range_m = 0.0;                    // mean distance from the camera to the object points (valid when ok)
  bool sigma_estimated = false;
  std::vector<PosePair> candidates;        // every solution the method found, best first
  double time_us = 0.0;                    // wall time of the whole call
};

PnpResult SolvePnp(Method method, const PnpProblem& problem, const PnpOptions& options = {});

}  // namespace imav::pnp
