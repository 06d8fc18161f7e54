// Measurement models and the prediction against finite differences and the analytic trajectory.
#include <gtest/gtest.h>

#include <cmath>

#include "imav_common/so3.h"
#include "imav_ekf/propagation.h"
#include "imav_ekf/updates.h"
#include "synthetic.h"

namespace imav::ekf {
namespace {

NominalState SomeState() {
  NominalState x;
  x.p = Eigen::Vector3d(2.0, -1.0, 1.4);
  x.v = Eigen::Vector3d(0.7, 0.3, -0.2);
  x.q = ExpQ(Eigen::Vector3d(0.15, -0.1, 0.8));
  x.bg = Eigen::Vector3d(0.01, -0.02, 0.005);
  x.ba = Eigen::Vector3d(0.1, 0.05, -0.08);
  x.bv = Eigen::Vector3d(0.03, -0.01, 0.02);
  x.op = Eigen::Vector3d(0.04, -0.05, 0.02);
  x.oq = Eigen::Vector3d(-0.006, 0.008, 0.01);
  return x;
}

NominalState Perturbed(const NominalState& x, int i, double eps) {
  NominalState y = x;
  ErrorVec dx = ErrorVec::Zero();
  dx(i) = eps;
  InjectError(y, dx);
  return y;
}

// r(x + dx) = r(x) - H dx to second order: central differences must match H to ~eps^2.
template <int N, typename Model>
void ExpectJacobian(const Model& model, const NominalState& x) {
  const auto l = model(x);
  const double eps = 1e-6;
  for (int i = 0; i < kErrorDim; ++i) {
    const auto plus = model(Perturbed(x, i, eps));
    const auto minus = model(Perturbed(x, i, -eps));
    const Eigen::Matrix<double, N, 1> numeric = -(plus.r - minus.r) / (2.0 * eps);
    EXPECT_LT((numeric - l.H.col(i)).norm(), 1e-7) << "error-state column " << i;
  }
}

TEST(Models, PoseJacobianMatchesFiniteDifferences) {
  PoseMeasurement m;
  m.p = Eigen::Vector3d(2.1, -0.9, 1.3);
  m.q = ExpQ(Eigen::Vector3d(0.1, -0.12, 0.82));
  ExpectJacobian<6>([&](const NominalState& x) { return PoseModel(x, m); }, SomeState());
}

TEST(Models, AltitudeJacobianMatchesFiniteDifferences) {
  AltitudeMeasurement m;
  m.range = 1.5;
  ExpectJacobian<1>([&](const NominalState& x) { return AltitudeModel(x, m); }, SomeState());
}

TEST(Models, VelocityJacobianMatchesFiniteDifferences) {
  VelocityMeasurement m;
  m.v_body = Eigen::Vector3d(0.5, -0.2, 0.1);
  ExpectJacobian<3>([&](const NominalState& x) { return VelocityModel(x, m); }, SomeState());
}

TEST(Models, AltitudeSeesTiltedRangeToTheFloor) {
  NominalState x = SomeState();
  AltitudeMeasurement m;
  m.range = x.p.z() / x.q.toRotationMatrix()(2, 2);  // slant range along body -z to z = 0
  EXPECT_NEAR(AltitudeModel(x, m).r(0), 0.0, 1e-15);
  EXPECT_GT(m.range, x.p.z());
}

TEST(Models, PoseNoiseRaisesSmallVariancesToTheFloor) {
  PoseInput cfg;
  PoseMeasurement m;
  m.cov = Matrix6d::Identity() * 1e-8;
  m.cov(0, 0) = 0.25;
  const Matrix6d R = PoseNoise(m, cfg);
  EXPECT_DOUBLE_EQ(R(0, 0), 0.25);  // larger than the floor: kept
  EXPECT_DOUBLE_EQ(R(1, 1), cfg.position_sigma_floor * cfg.position_sigma_floor);
  EXPECT_DOUBLE_EQ(R(5, 5), cfg.orientation_sigma_floor * cfg.orientation_sigma_floor);
}

TEST(Models, ChiSquareTableIsTheNinetyNinePercentQuantile) {
  for (int k = 1; k <= 6; ++k) EXPECT_NEAR(ChiSquare99(k), test::ChiSquareQuantile(0.99, k), 0.01 * ChiSquare99(k)) << k;  // WH: < 1 %
}

// Noise-free IMU from the analytic trajectory integrates back onto it. The scheme is exact for
// an acceleration linear over a sample, so over 2 s at 200 Hz the error is set by the third
// derivative (~1 m/s^3 here): well below a millimetre.
TEST(Propagation, NoiseFreeImuFollowsTheTrajectory) {
  const ImuNoise noise;
  const test::Truth start = test::TrajectoryAt(1.0);
  NominalState x = start.x;
  ErrorCov P = ErrorCov::Identity() * 1e-6;
  ImuSample prev{start.t, start.omega_body, start.force_body};
  for (int k = 1; k <= 400; ++k) {
    const test::Truth s = test::TrajectoryAt(1.0 + k * 0.005);
    const ImuSample cur{s.t, s.omega_body, s.force_body};
    Propagate(x, P, prev, cur, noise, 0.0, 9.81);
    prev = cur;
  }
  const test::Truth end = test::TrajectoryAt(3.0);
  const auto e = test::Error9(x, end.x);
  EXPECT_LT(e.segment<3>(0).norm(), 1e-3);
  EXPECT_LT(e.segment<3>(3).norm(), 1e-3);
  EXPECT_LT(e.segment<3>(6).norm(), 1e-4);
}

// The covariance moves errors as the nominal dynamics do: with negligible process noise and
// P0 = eps^2 e_i e_i^T, P1 = (F e_i eps)(F e_i eps)^T, and F e_i eps is the difference between
// propagating x0 + eps e_i and x0.
TEST(Propagation, CovarianceTransitionMatchesPerturbedNominals) {
  ImuNoise negligible{1e-15, 1e-15, 1e-15, 1e-15};
  const test::Truth s0 = test::TrajectoryAt(2.0), s1 = test::TrajectoryAt(2.01);
  const ImuSample a{s0.t, s0.omega_body, s0.force_body}, b{s1.t, s1.omega_body, s1.force_body};
  NominalState x0 = s0.x;
  x0.bg = Eigen::Vector3d(0.01, -0.02, 0.03);
  x0.ba = Eigen::Vector3d(0.1, -0.2, 0.05);
  x0.bv = Eigen::Vector3d(0.02, 0.01, -0.03);
  x0.op = Eigen::Vector3d(0.05, -0.04, 0.03);
  x0.oq = Eigen::Vector3d(0.01, -0.005, 0.008);
  const PoseOffsetModel offset{1e-12, 1e-12, 0.5};  // decaying, next to no driving noise
  NominalState ref = x0;
  ErrorCov unused = ErrorCov::Zero();
  Propagate(ref, unused, a, b, negligible, 0.0, 9.81, offset);
  const double eps = 1e-6;
  for (int i = 0; i < kErrorDim; ++i) {
    NominalState y = Perturbed(x0, i, eps);
    ErrorCov P = ErrorCov::Zero();
    P(i, i) = eps * eps;
    Propagate(y, P, a, b, negligible, 0.0, 9.81, offset);
    ErrorVec d;
    d.segment<3>(kP) = y.p - ref.p;
    d.segment<3>(kV) = y.v - ref.v;
    d.segment<3>(kTh) = LogQ(ref.q.conjugate() * y.q);
    d.segment<3>(kBg) = y.bg - ref.bg;
    d.segment<3>(kBa) = y.ba - ref.ba;
    d.segment<3>(kBv) = y.bv - ref.bv;
    d.segment<3>(kOp) = y.op - ref.op;
    d.segment<3>(kOq) = y.oq - ref.oq;
    // First-order transition: agreement to a few percent of the propagated error (dt = 10 ms).
    const ErrorCov expected = d * d.transpose();
    EXPECT_LT((P - expected).norm(), 0.03 * expected.norm() + 1e-20) << "error-state " << i;
  }
}

// The poses' offsets are first-order Gauss-Markov: the nominal decays by Exp(-dt / tau), and a
// variance at the stationary sigma^2 stays there exactly, whatever the step (so a flight's length
// never shrinks or grows what the filter allows for a calibration's error); one below rises to it.
TEST(Propagation, PoseOffsetIsAStationaryGaussMarkovProcess) {
  const PoseOffsetModel offset{0.06, 0.01, 1.5};
  const test::Truth s0 = test::TrajectoryAt(2.0);
  NominalState x = s0.x;
  x.op = Eigen::Vector3d(0.1, -0.2, 0.3);
  ErrorCov P = ErrorCov::Zero();
  P.block<3, 3>(kOp, kOp) = Eigen::Matrix3d::Identity() * 0.06 * 0.06;
  P.block<3, 3>(kOq, kOq) = Eigen::Matrix3d::Identity() * 0.01 * 0.01 * 0.25;
  ImuSample a{s0.t, s0.omega_body, s0.force_body};
  double t = s0.t;
  for (const double dt : {0.005, 0.02, 0.3, 1.0}) {
    t += dt;
    const test::Truth s = test::TrajectoryAt(t);
    const ImuSample b{s.t, s.omega_body, s.force_body};
    Propagate(x, P, a, b, ImuNoise{}, 0.0, 9.81, offset);
    a = b;
  }
  const double decay = std::exp(-(t - s0.t) / 1.5);
  EXPECT_LT((x.op - decay * Eigen::Vector3d(0.1, -0.2, 0.3)).norm(), 1e-15);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(P(kOp + i, kOp + i), 0.06 * 0.06, 1e-15);
    const double expected = 0.01 * 0.01 * (1.0 - 0.75 * decay * decay);  // 1/4 of sigma^2 at the start
    EXPECT_NEAR(P(kOq + i, kOq + i), expected, 1e-15);
    EXPECT_DOUBLE_EQ(P(kOp + i, kP + i), 0.0);  // no coupling to the motion
  }
}

TEST(Propagation, InterpolationIsLinearAndClamped) {
  const ImuSample a{1.0, Eigen::Vector3d(1, 2, 3), Eigen::Vector3d(0, 0, 9)};
  const ImuSample b{2.0, Eigen::Vector3d(3, 2, 1), Eigen::Vector3d(0, 0, 11)};
  const ImuSample m = Interpolate(a, b, 1.25);
  EXPECT_DOUBLE_EQ(m.t, 1.25);
  EXPECT_LT((m.gyro - Eigen::Vector3d(1.5, 2, 2.5)).norm(), 1e-15);
  EXPECT_LT((m.accel - Eigen::Vector3d(0, 0, 9.5)).norm(), 1e-15);
  EXPECT_DOUBLE_EQ(Interpolate(a, b, 5.0).t, 2.0);
  EXPECT_DOUBLE_EQ(Interpolate(a, b, 0.0).t, 1.0);
}

}  // namespace
}  // namespace imav::ekf
