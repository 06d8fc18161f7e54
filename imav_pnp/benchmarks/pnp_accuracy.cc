// pnp_accuracy: every method on the literature's protocols (docs/background/pnp.md), as Markdown.
//   1. Li's planar protocol, point-count sweep at sigma 3 px.
//   2. Li's planar protocol, noise sweep for n = 4 and 5.
//   3. The arena's façade (window: 4 corners; door + window: 8), AR.Drone front camera with its
//      lens distortion, about 10 m away.
//   4. The target: façade, 8 points, sigma 1 px: refined's camera-position RMS against a
//      maximum-likelihood reference (OpenCV SOLVEPNP_ITERATIVE on centred points with the same
//      camera model, started from the true pose), and both against the Cramér-Rao bound.
//   5. refined's covariance against Monte Carlo (mean NEES) as the façade recedes.
// Every method sees the same noisy cases. Errors: rotation = Li's largest column angle, translation
// relative to |t|, position = camera centre. fail = not ok; gross = ok but the position error is
// beyond 5 sigma of the bound. RMS and median are over the ok trials; the bound over all.
// Usage: pnp_accuracy [--trials N] (default 1000). Exit 1 when the target check fails.
#include <Eigen/Cholesky>
#include <cstdio>
#include <cstring>
#include <iostream>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <string>

#include "accuracy_stats.h"
#include "imav_common/config_paths.h"
#include "imav_common/so3.h"
#include "imav_pnp/covariance.h"

namespace imav::pnp {
namespace {

double BoundPositionVar(const SyntheticCase& c, double sigma) {
  const Matrix6d bound = CramerRaoBound(c.problem.K, c.problem.dist, c.problem.object_points, c.R, c.t, sigma);
  return CameraCentreCovariance(c.R, c.t, bound).trace();
}

PnpOptions OptionsFor(double sigma) {
  PnpOptions o;
  o.max_reproj_rms_px = std::max(10.0, 4.0 * sigma);  // noise alone must not count as a failure
  return o;
}

// One table section: every method on the same `trials` cases from `make`.
template <class MakeCase>
void Section(const std::string& setting, int trials, double sigma, uint64_t seed, const MakeCase& make) {
  std::mt19937_64 rng(seed);
  std::vector<SyntheticCase> cases;
  std::vector<double> bounds;
  for (int k = 0; k < trials; ++k) {
    cases.push_back(make(rng));
    bounds.push_back(BoundPositionVar(cases.back(), sigma));
  }
  for (Method m : AllMethods()) {
    std::vector<Trial> out;
    for (int k = 0; k < trials; ++k) out.push_back(Evaluate(SolvePnp(m, cases[k].problem, OptionsFor(sigma)), cases[k], bounds[k]));
    std::cout << MarkdownRow(setting, MethodName(m), Summarise(out));
  }
}

// OpenCV's LM from the true pose on centred object points, with the true camera model.
Eigen::Vector3d ReferenceCentre(const SyntheticCase& c) {
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (const auto& X : c.problem.object_points) centroid += X / c.problem.object_points.size();
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (size_t j = 0; j < c.problem.object_points.size(); ++j) {
    const Eigen::Vector3d X = c.problem.object_points[j] - centroid;
    object.emplace_back(X.x(), X.y(), X.z());
    image.emplace_back(c.problem.image_points[j].x(), c.problem.image_points[j].y());
  }
  cv::Mat K, D(1, 5, CV_64F), rvec, tvec, R_cv;
  cv::eigen2cv(c.problem.K, K);
  for (int k = 0; k < 5; ++k) D.at<double>(k) = c.problem.dist[k];
  const Eigen::Vector3d w = Log(c.R), t_centred = c.t + c.R * centroid;
  cv::eigen2cv(w, rvec);
  cv::eigen2cv(t_centred, tvec);
  cv::solvePnP(object, image, K, D, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  cv::Rodrigues(rvec, R_cv);
  Eigen::Matrix3d R;
  Eigen::Vector3d t;
  cv::cv2eigen(R_cv, R);
  cv::cv2eigen(tvec, t);
  return -R.transpose() * t + centroid;  // centre in the centred frame, shifted back
}

bool TargetCheck(const Arena& arena, const CameraModel& camera, int trials) {
  std::mt19937_64 rng(4242);
  double refined2 = 0.0, reference2 = 0.0, bound2 = 0.0;
  int refined_fail = 0;
  for (int k = 0; k < trials; ++k) {
    const SyntheticCase c = FacadeCase(arena, camera, 8, 10.0, 1.0, rng);
    const Eigen::Vector3d C = -c.R.transpose() * c.t;
    const PnpResult r = SolvePnp(Method::kRefined, c.problem, OptionsFor(1.0));
    if (!r.ok) {
      ++refined_fail;
      continue;
    }
    refined2 += ((-r.R.transpose() * r.t) - C).squaredNorm();
    reference2 += (ReferenceCentre(c) - C).squaredNorm();
    bound2 += BoundPositionVar(c, 1.0);
  }
  const int n = trials - refined_fail;
  const double refined = std::sqrt(refined2 / n), reference = std::sqrt(reference2 / n), bound = std::sqrt(bound2 / n);
  const bool pass = refined_fail == 0 && refined <= 1.02 * reference;
  std::printf("| quantity | value |\n| --- | ---: |\n");
  std::printf("| trials (refined failures) | %d (%d) |\n", trials, refined_fail);
  std::printf("| refined position RMS (m) | %.4f |\n", refined);
  std::printf("| ML reference (ITERATIVE from the truth) position RMS (m) | %.4f |\n", reference);
  std::printf("| Cramér-Rao bound position RMS (m) | %.4f |\n", bound);
  std::printf("| refined / reference (target <= 1.02) | %.4f |\n", refined / reference);
  std::printf("| refined / bound | %.4f |\n", refined / bound);
  std::printf("| reference / bound | %.4f |\n", reference / bound);
  std::printf("| target | %s |\n\n", pass ? "PASS" : "FAIL");
  return pass;
}

void NeesByDistance(const Arena& arena, const CameraModel& camera, int trials) {
  std::printf("| distance (m) | mean NEES (6 if consistent) | 95 %% band | position RMS / CRB |\n| ---: | ---: | :---: | ---: |\n");
  for (double d : {6.0, 8.0, 10.0, 12.0, 14.0}) {
    std::mt19937_64 rng(500 + static_cast<int>(d));
    double nees = 0.0, pos2 = 0.0, bound2 = 0.0;
    int ok = 0;
    for (int k = 0; k < trials; ++k) {
      SyntheticCase c = FacadeCase(arena, camera, 8, d, 1.0, rng);
      c.problem.sigma_px.assign(8, 1.0);
      const PnpResult r = SolvePnp(Method::kRefined, c.problem, OptionsFor(1.0));
      if (!r.ok) continue;
      ++ok;
      Eigen::Matrix<double, 6, 1> e;
      e.head<3>() = Log(r.R * c.R.transpose());
      e.tail<3>() = r.t - c.t;
      nees += e.dot(r.covariance.ldlt().solve(e));
      pos2 += ((-r.R.transpose() * r.t) - (-c.R.transpose() * c.t)).squaredNorm();
      bound2 += BoundPositionVar(c, 1.0);
    }
    const double half = 1.96 * std::sqrt(12.0 * ok) / ok;
    std::printf("| %.0f | %.2f | %.2f - %.2f | %.3f |\n", d, nees / ok, 6.0 - half, 6.0 + half, std::sqrt(pos2 / bound2));
  }
  std::printf("\n");
}

}  // namespace
}  // namespace imav::pnp

int main(int argc, char** argv) {
  using namespace imav::pnp;
  int trials = 1000;
  for (int i = 1; i < argc; ++i) {
    if (std::strcmp(argv[i], "--trials") == 0 && i + 1 < argc) {
      trials = std::atoi(argv[++i]);
    } else {
      std::cerr << "usage: pnp_accuracy [--trials N]\n";
      return 2;
    }
  }
  if (trials < 10) {
    std::cerr << "pnp_accuracy: --trials must be at least 10\n";
    return 2;
  }
  const imav::Arena arena = imav::LoadArena(imav::DefaultArenaPath());
  const imav::CameraModel camera = imav::LoadCameraInfoYaml(imav::DefaultCameraInfoPath());

  std::printf("## Li's planar protocol: point-count sweep, sigma 3 px (%d trials each)\n\n%s", trials,
              MarkdownHeader().c_str());
  for (int n : {4, 6, 8, 12, 20}) {
    Section("n=" + std::to_string(n), trials, 3.0, 1000 + n, [n](std::mt19937_64& r) { return LiPlanarCase(n, 3.0, r); });
  }
  std::printf("\n## Li's planar protocol: noise sweep, n = 4 and 5 (%d trials each)\n\n%s", trials,
              MarkdownHeader().c_str());
  for (int n : {4, 5}) {
    for (double sigma : {0.5, 2.0, 5.0}) {
      char setting[64];
      std::snprintf(setting, sizeof(setting), "n=%d σ=%.1f", n, sigma);
      Section(setting, trials, sigma, 2000 + 10 * n + static_cast<int>(10 * sigma),
              [n, sigma](std::mt19937_64& r) { return LiPlanarCase(n, sigma, r); });
    }
  }
  std::printf("\n## Façade: window (n=4) or door + window (n=8), AR.Drone camera, 10 m (%d trials each)\n\n%s",
              trials, MarkdownHeader().c_str());
  for (int n : {4, 8}) {
    for (double sigma : {0.5, 1.0, 2.0}) {
      char setting[64];
      std::snprintf(setting, sizeof(setting), "n=%d σ=%.1f", n, sigma);
      Section(setting, trials, sigma, 3000 + 10 * n + static_cast<int>(10 * sigma),
              [&, n, sigma](std::mt19937_64& r) { return FacadeCase(arena, camera, n, 10.0, sigma, r); });
    }
  }
  std::printf("\n## Target: façade, 8 points, sigma 1 px, 10 m\n\n");
  const bool pass = TargetCheck(arena, camera, trials);
  std::printf("## refined's covariance against Monte Carlo (façade, 8 points, sigma 1 px)\n\n");
  NeesByDistance(arena, camera, trials);
  return pass ? 0 : 1;
}
