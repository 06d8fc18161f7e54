// Pins OpenCV EPnP's behaviour on coplanar points, which the paper's EPnP row depends on. Its
// four control points come from a PCA of the object points; for coplanar points the fourth
// collapses onto the centroid and the answer is decided by rounding noise: even noise-free it is
// sometimes exact and often tens of degrees off, and with 1 px noise the median error is tens of
// degrees (pnp.md measured 30-65 deg). On non-coplanar points (n >= 5) the same wrapper is
// exact. We keep it so on purpose.
#include <gtest/gtest.h>

#include <algorithm>

#include "imav_common/so3.h"
#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

constexpr double kDeg = M_PI / 180.0;

// Sorted rotation errors (rad) of `method` on Li's planar protocol, n = 4..8.
std::vector<double> RotationErrors(Method method, double sigma_px, bool coplanar) {
  std::mt19937_64 rng(21);
  std::vector<double> errors;
  PnpOptions loose;
  loose.max_reproj_rms_px = 1e9;  // judge the pose, not the reprojection
  for (int k = 0; k < 200; ++k) {
    SyntheticCase c = LiPlanarCase(coplanar ? 4 + k % 5 : 5 + k % 4, sigma_px, rng);
    if (!coplanar) {
      for (auto& X : c.problem.object_points) X.z() = std::uniform_real_distribution<double>(-2.0, 2.0)(rng);
      MakeImagePoints(&c, sigma_px, rng);
    }
    const PnpResult r = SolvePnp(method, c.problem, loose);
    errors.push_back(r.ok ? RotationAngle(r.R, c.R) : M_PI);  // a failure counts as the worst error
  }
  std::sort(errors.begin(), errors.end());
  return errors;
}

double Quantile(const std::vector<double>& sorted, double q) { return sorted[static_cast<size_t>(q * (sorted.size() - 1))]; }

TEST(EpnpCoplanar, NoiseFreeCoplanarPointsOftenGiveGrossErrors) {
  const std::vector<double> e = RotationErrors(Method::kEpnp, 0.0, true);
  EXPECT_GT(Quantile(e, 0.9), 10.0 * kDeg) << "EPnP became reliable on coplanar points: the paper's EPnP row no longer applies";
}

TEST(EpnpCoplanar, WithOnePixelNoiseTheMedianErrorIsTensOfDegrees) {
  const std::vector<double> epnp = RotationErrors(Method::kEpnp, 1.0, true);
  const std::vector<double> refined = RotationErrors(Method::kRefined, 1.0, true);
  EXPECT_GT(Quantile(epnp, 0.5), 10.0 * kDeg);
  EXPECT_LT(Quantile(refined, 0.5), 2.0 * kDeg);  // the same cases are not hard
}

TEST(EpnpCoplanar, IsExactOnNonCoplanarNoiseFreePoints) {
  const std::vector<double> e = RotationErrors(Method::kEpnp, 0.0, false);
  EXPECT_LT(e.back(), 1e-6);
}

}  // namespace
}  // namespace imav::pnp
