#include <gtest/gtest.h>

#include "imav_ekf/so3.h"

namespace imav::ekf {
namespace {

TEST(So3, HatIsTheCrossProduct) {
  const Eigen::Vector3d a(0.3, -1.2, 2.0), b(-0.7, 0.4, 1.1);
  EXPECT_LT((Hat(a) * b - a.cross(b)).norm(), 1e-15);
}

TEST(So3, ExpLogRoundTripFromZeroToNearPi) {
  const Eigen::Vector3d axis = Eigen::Vector3d(1.0, -2.0, 0.5).normalized();
  for (double angle : {0.0, 1e-12, 1e-9, 1e-6, 0.1, 1.0, 3.0, M_PI - 1e-6}) {
    const Eigen::Vector3d w = angle * axis;
    const Eigen::Quaterniond q = ExpQ(w);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15) << angle;
    EXPECT_LT((LogQ(q) - w).norm(), 1e-9 * std::max(1.0, angle)) << angle;
    const Eigen::AngleAxisd ref(angle, axis);
    EXPECT_LT((q.toRotationMatrix() - ref.toRotationMatrix()).norm(), 1e-14) << angle;
  }
}

TEST(So3, LogTakesTheShortWayForEitherSign) {
  const Eigen::Quaterniond q = ExpQ(Eigen::Vector3d(0.2, 0.1, -0.3));
  const Eigen::Quaterniond minus_q(-q.w(), -q.x(), -q.y(), -q.z());
  EXPECT_LT((LogQ(q) - LogQ(minus_q)).norm(), 1e-15);
}

}  // namespace
}  // namespace imav::ekf
