// Every bad or degenerate input through the library: never ok, and a reason that names it. And
// whatever the input, no method returns ok with NaN or a point behind the camera.
#include <gtest/gtest.h>

#include <cmath>

#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

PnpProblem GoodProblem() {
  std::mt19937_64 rng(5);
  return PlanarTargetCase(6, 2.0, 6.0, Eigen::Vector3d(1, 2, 3), 0.5, rng).problem;
}

void ExpectRejected(const PnpProblem& problem, const std::string& reason_part, const std::string& what) {
  for (Method m : AllMethods()) {
    const PnpResult r = SolvePnp(m, problem);
    EXPECT_FALSE(r.ok) << what << " " << MethodName(m);
    EXPECT_NE(r.status.find(reason_part), std::string::npos)
        << what << " " << MethodName(m) << ": status '" << r.status << "' should mention '" << reason_part << "'";
  }
}

TEST(Degenerate, TheGoodProblemIsSolvedByEveryMethodButEpnp) {
  for (Method m : AllMethods()) {
    if (m != Method::kEpnp) {
      EXPECT_TRUE(SolvePnp(m, GoodProblem()).ok) << MethodName(m);
    }
  }
}

TEST(Degenerate, PointCounts) {
  PnpProblem p = GoodProblem();
  p.image_points.pop_back();
  ExpectRejected(p, "counts differ", "mismatched");
  p = GoodProblem();
  p.object_points.resize(3);
  p.image_points.resize(3);
  ExpectRejected(p, "fewer than 4 points", "three points");
  p.object_points.clear();
  p.image_points.clear();
  ExpectRejected(p, "fewer than 4 points", "no points");
}

TEST(Degenerate, NonFiniteValues) {
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  PnpProblem p = GoodProblem();
  p.object_points[2].y() = nan;
  ExpectRejected(p, "object_points[2] is not finite", "NaN object point");
  p = GoodProblem();
  p.image_points[4].x() = inf;
  ExpectRejected(p, "image_points[4] is not finite", "inf image point");
  p = GoodProblem();
  p.K(0, 2) = nan;
  ExpectRejected(p, "non-finite", "NaN in K");
  p = GoodProblem();
  p.dist[1] = nan;
  ExpectRejected(p, "distortion", "NaN distortion");
}

TEST(Degenerate, Geometry) {
  PnpProblem p = GoodProblem();
  for (size_t j = 0; j < p.object_points.size(); ++j) p.object_points[j] = Eigen::Vector3d(1.0 + 0.3 * j, 2.0 - 0.1 * j, 3.0);
  ExpectRejected(p, "collinear", "collinear object points");
  p = GoodProblem();
  p.object_points[3] = p.object_points[1];
  ExpectRejected(p, "object points 1 and 3 coincide", "duplicate");
  // The camera in the plane of the points: the image is a line.
  p = GoodProblem();
  for (size_t j = 0; j < p.object_points.size(); ++j) {
    p.object_points[j] = Eigen::Vector3d(0.2 * j - 0.5, 0.0, 5.0 + 0.37 * j * j);
    p.image_points[j] = Eigen::Vector2d(p.K(0, 0) * p.object_points[j].x() / p.object_points[j].z() + p.K(0, 2), p.K(1, 2));
  }
  ExpectRejected(p, "image points are collinear", "camera in the plane");
}

TEST(Degenerate, CameraMatrixSigmaAndPrior) {
  PnpProblem p = GoodProblem();
  p.K(0, 0) = -600.0;
  ExpectRejected(p, "focal lengths", "negative focal length");
  p = GoodProblem();
  p.K(2, 0) = 0.1;
  ExpectRejected(p, "upper triangular", "not a camera matrix");
  p = GoodProblem();
  p.sigma_px = {1.0, 1.0};
  ExpectRejected(p, "sigma_px has 2 entries", "sigma count");
  p.sigma_px.assign(6, 1.0);
  p.sigma_px[5] = 0.0;
  ExpectRejected(p, "sigma_px[5] must be positive", "zero sigma");
  p = GoodProblem();
  p.prior = PosePrior();
  p.prior->R(0, 0) = 2.0;
  ExpectRejected(p, "not a rotation", "bad prior rotation");
  p.prior = PosePrior();
  p.prior->covariance(1, 1) = -1.0;
  ExpectRejected(p, "not positive definite", "bad prior covariance");
}

TEST(Degenerate, IppeRefusesNonCoplanarPoints) {
  std::mt19937_64 rng(6);
  SyntheticCase c = PlanarTargetCase(6, 2.0, 6.0, Eigen::Vector3d::Zero(), 0.0, rng);
  c.problem.object_points[0] += 0.3 * (c.problem.object_points[1] - c.problem.object_points[2]).cross(
                                          c.problem.object_points[3] - c.problem.object_points[2]).normalized();
  MakeImagePoints(&c, 0.0, rng);
  const PnpResult r = SolvePnp(Method::kIppe, c.problem);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.status.find("coplanar"), std::string::npos) << r.status;
  EXPECT_TRUE(SolvePnp(Method::kRefined, c.problem).ok);  // refined falls back to RPnP starts
  EXPECT_TRUE(SolvePnp(Method::kRpnp, c.problem).ok);
}

TEST(Degenerate, AGrossOutlierFailsTheReprojectionCheck) {
  PnpProblem p = GoodProblem();
  p.image_points[2] += Eigen::Vector2d(120.0, -90.0);
  for (Method m : AllMethods()) {
    const PnpResult r = SolvePnp(m, p);
    EXPECT_FALSE(r.ok) << MethodName(m);
    EXPECT_NE(r.status.find("reprojection RMS"), std::string::npos) << MethodName(m) << ": " << r.status;
  }
}

TEST(Degenerate, GarbageNeverComesBackOkBehindTheCameraOrNonFinite) {
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  PnpOptions loose;
  loose.max_reproj_rms_px = 1e9;  // let every solution through to the cheirality check
  int ok_results = 0;
  for (int k = 0; k < 100; ++k) {
    PnpProblem p = GoodProblem();
    for (auto& X : p.object_points) X = Eigen::Vector3d(u(rng), u(rng), 0.0) * 3.0;
    for (auto& x : p.image_points) x = Eigen::Vector2d(320 + 300 * u(rng), 240 + 220 * u(rng));
    for (Method m : AllMethods()) {
      const PnpResult r = SolvePnp(m, p, loose);
      if (!r.ok) continue;
      ++ok_results;
      ASSERT_TRUE(r.R.allFinite() && r.t.allFinite() && r.covariance.allFinite()) << MethodName(m);
      for (const auto& X : p.object_points) EXPECT_GE((r.R * X + r.t).z(), loose.min_depth_m) << MethodName(m);
      EXPECT_TRUE(std::isfinite(r.reproj_rms_px));
    }
  }
  EXPECT_GT(ok_results, 0);  // the check above saw real solutions
}

}  // namespace
}  // namespace imav::pnp
