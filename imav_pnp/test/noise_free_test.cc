// Noise-free planar problems, 4-8 points, near and far, world offsets up to hundreds of metres:
// every method but epnp (coplanar-degenerate, see epnp_coplanar_test.cc) recovers the pose to
// 1e-6 relative error. Relative error: rotation angle (rad) and camera-centre error divided by
// the camera's distance to the points. The result's range is the points' mean distance.
#include <gtest/gtest.h>

#include "imav_common/so3.h"
#include "imav_pnp/pnp.h"
#include "imav_pnp/synthetic.h"

namespace imav::pnp {
namespace {

struct Scene {
  double size, distance;
  Eigen::Vector3d offset;
};

TEST(NoiseFree, EveryMethodButEpnpRecoversPlanarPoses) {
  const Scene scenes[] = {{1.0, 1.5, {0, 0, 0}},      {1.0, 3.0, {12.0, -4.0, 1.5}},  {4.0, 10.0, {250.0, 0, 0}},
                          {2.0, 30.0, {-500.0, 300.0, 20.0}}, {8.0, 60.0, {480.0, -520.0, 3.0}}};
  std::mt19937_64 rng(7);
  int checked = 0;
  for (Method m : AllMethods()) {
    if (m == Method::kEpnp) continue;
    for (const Scene& s : scenes) {
      for (int n = 4; n <= 8; ++n) {
        for (int trial = 0; trial < 4; ++trial) {
          const SyntheticCase c = PlanarTargetCase(n, s.size, s.distance, s.offset, 0.0, rng);
          const PnpResult r = SolvePnp(m, c.problem);
          const std::string where = MethodName(m) + " n=" + std::to_string(n) + " distance " +
                                    std::to_string(s.distance) + " offset " + std::to_string(s.offset.norm());
          ASSERT_TRUE(r.ok) << where << ": " << r.status;
          const Eigen::Vector3d C = -r.R.transpose() * r.t, C_true = -c.R.transpose() * c.t;
          EXPECT_LT(RotationAngle(r.R, c.R), 1e-6) << where;
          EXPECT_LT((C - C_true).norm() / s.distance, 1e-6) << where;
          EXPECT_LT(r.reproj_rms_px, 1e-4) << where;
          double range = 0.0;  // the mean distance from the true camera to the points
          for (const Eigen::Vector3d& X : c.problem.object_points) range += (c.R * X + c.t).norm();
          range /= static_cast<double>(c.problem.object_points.size());
          EXPECT_NEAR(r.range_m, range, 1e-6 * range) << where;
          ++checked;
        }
      }
    }
  }
  EXPECT_EQ(checked, 5 * 5 * 5 * 4);
}

}  // namespace
}  // namespace imav::pnp
