#include "imav_pnp/solvers/rpnp.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "imav_pnp/kabsch.h"
#include "imav_pnp/polynomial.h"

namespace imav::pnp {
namespace {

// The pair of rays with the smallest dot product (the longest edge in the image).
std::pair<int, int> LongestEdge(const Eigen::Matrix3Xd& v) {
  const int n = static_cast<int>(v.cols());
  std::pair<int, int> best{0, 1};
  double best_dot = 2.0;
  auto consider = [&](int i, int j) {
    const double d = v.col(i).dot(v.col(j));
    if (d < best_dot) {
      best_dot = d;
      best = {i, j};
    }
  };
  if (n <= 8) {
    for (int i = 0; i < n; ++i) {
      for (int j = i + 1; j < n; ++j) consider(i, j);
    }
  } else {
    uint32_t state = 0x9E3779B9u;  // fixed seed: the same input always picks the same edge
    for (int k = 0; k < n; ++k) {
      state = state * 1664525u + 1013904223u;
      const int i = static_cast<int>((state >> 8) % n);
      state = state * 1664525u + 1013904223u;
      const int j = static_cast<int>((state >> 8) % n);
      if (i != j) consider(std::min(i, j), std::max(i, j));
    }
  }
  return best;
}

// A right-handed frame whose first axis is x (unit): the other two by a fixed rule.
Eigen::Matrix3d FrameAlong(const Eigen::Vector3d& x) {
  Eigen::Vector3d helper = Eigen::Vector3d::Zero();
  int k = 0;
  x.cwiseAbs().minCoeff(&k);
  helper(k) = 1.0;
  Eigen::Matrix3d F;
  F.col(0) = x;
  F.col(1) = (helper - helper.dot(x) * x).normalized();
  F.col(2) = x.cross(F.col(1));
  return F;
}

double ReprojectionSquared(const Pose& pose, const Eigen::Matrix3Xd& X, const Eigen::Matrix2Xd& uv) {
  double sum = 0.0;
  for (int j = 0; j < X.cols(); ++j) {
    const Eigen::Vector3d x = pose.R * X.col(j) + pose.t;
    sum += (x.head<2>() / x.z() - uv.col(j)).squaredNorm();
  }
  return std::isfinite(sum) ? sum : std::numeric_limits<double>::infinity();
}

}  // namespace

int SolveRpnp(const PreparedProblem& p, const PnpOptions&, std::vector<Pose>* poses, std::string* failure) {
  poses->clear();
  const int n = p.n;
  const Eigen::Matrix3Xd& v = p.bearings;
  const Eigen::Matrix3Xd& X = p.object_local;
  const auto [i1, i2] = LongestEdge(v);

  // Object points in the edge frame: origin at the edge's midpoint, x along P1 -> P2.
  const Eigen::Vector3d P1 = X.col(i1), P2 = X.col(i2);
  const double D12 = (P2 - P1).norm();
  const Eigen::Matrix3d E = FrameAlong((P2 - P1) / D12);
  const Eigen::Vector3d mid = 0.5 * (P1 + P2);
  const Eigen::Matrix3Xd Y = E.transpose() * (X.colwise() - mid);

  // One quartic per other point; F'(t) = 2 sum f_i f_i'.
  const double c12 = v.col(i1).dot(v.col(i2));
  const Polynomial r{c12, 1.0};                  // r(t) = c12 + t
  const Polynomial g{1.0 - c12 * c12, 0.0, 1.0};  // 1 + r^2 - 2 r c12
  Polynomial dF;
  dF.degree = 7;
  for (int i = 0; i < n; ++i) {
    if (i == i1 || i == i2) continue;
    const double c1i = v.col(i1).dot(v.col(i)), c2i = v.col(i2).dot(v.col(i));
    const double K1 = (X.col(i) - P1).squaredNorm() / (D12 * D12);
    const double K2 = (X.col(i) - P2).squaredNorm() / (D12 * D12);
    const Polynomial N = r * r - Polynomial{1.0} + (K1 - K2) * g;
    const Polynomial Dn = 2.0 * (c2i * r - Polynomial{c1i});
    const Polynomial f = N * N - (2.0 * c1i) * (N * Dn) + (Polynomial{1.0} - K1 * g) * (Dn * Dn);
    dF = dF + 2.0 * (f * f.Derivative());
  }
  const Polynomial d2F = dF.Derivative();
  std::vector<double> roots;
  for (double t : RealRoots(dF, -c12, std::numeric_limits<double>::infinity())) {  // r = c12 + t >= 0
    if (c12 + t > 0.0 && d2F(t) >= 0.0) roots.push_back(t);
  }
  if (roots.empty()) {
    *failure = "rpnp: no admissible root of F'(t) (no positive depth ratio at a minimum)";
    return 0;
  }

  std::vector<std::pair<double, Pose>> scored;
  for (double t : roots) {
    // Both end points on their rays: their camera-frame direction is the rotation's first axis.
    const double d1 = D12 / std::sqrt(g(t));
    const Eigen::Vector3d Q1 = d1 * v.col(i1), Q2 = (c12 + t) * d1 * v.col(i2);
    const Eigen::Matrix3d Q = FrameAlong((Q2 - Q1).normalized());
    // x_cam = Q Rx(a) Y + t: linear in (c, s, t) with c = cos a, s = sin a. Rows x - u z = 0 and
    // y - v z = 0, columns (c, s, tx, ty, tz, 1).
    Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
    for (int j = 0; j < n; ++j) {
      const Eigen::Vector3d a0 = Q.col(0) * Y(0, j);
      const Eigen::Vector3d ac = Q.col(1) * Y(1, j) + Q.col(2) * Y(2, j);
      const Eigen::Vector3d as = Q.col(2) * Y(1, j) - Q.col(1) * Y(2, j);
      for (int row = 0; row < 2; ++row) {
        const double uv = p.normalised(row, j);
        Eigen::Matrix<double, 6, 1> A;
        A << ac(row) - uv * ac.z(), as(row) - uv * as.z(), row == 0 ? 1.0 : 0.0, row == 1 ? 1.0 : 0.0, -uv,
            a0(row) - uv * a0.z();
        M.noalias() += A * A.transpose();
      }
    }
    const Eigen::Matrix3d Mtt = M.block<3, 3>(2, 2);
    Eigen::Matrix3d Myt;  // rows (c, s, 1), columns t
    Myt << M.block<1, 3>(0, 2), M.block<1, 3>(1, 2), M.block<1, 3>(5, 2);
    Eigen::Matrix3d Myy;
    const int idx[3] = {0, 1, 5};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) Myy(a, b) = M(idx[a], idx[b]);
    }
    const Eigen::LDLT<Eigen::Matrix3d> Mtt_ldlt(Mtt);
    const Eigen::Matrix3d S = Myy - Myt * Mtt_ldlt.solve(Myt.transpose());
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig;
    eig.computeDirect(S);  // closed form: the smallest eigenvalue is well separated
    const Eigen::Vector3d y = eig.eigenvectors().col(0);
    if (!(std::abs(y(2)) > 0.0)) continue;
    const double angle = std::atan2(y(1) / y(2), y(0) / y(2));
    const Eigen::Vector3d cs1(std::cos(angle), std::sin(angle), 1.0);
    Eigen::Matrix3d Rx;
    Rx << 1.0, 0.0, 0.0, 0.0, cs1(0), -cs1(1), 0.0, cs1(1), cs1(0);
    Pose pose;
    pose.R = Q * Rx * E.transpose();
    pose.t = -Mtt_ldlt.solve(Myt.transpose() * cs1) - pose.R * mid;
    if (!pose.R.allFinite() || !pose.t.allFinite()) continue;

    // Points back on their own rays at their estimated depths, then a rigid alignment.
    Eigen::Matrix3Xd on_rays(3, n);
    for (int j = 0; j < n; ++j) {
      const double depth = (pose.R * X.col(j) + pose.t).z();
      on_rays.col(j) = depth * p.normalised.col(j).homogeneous();
    }
    Pose aligned;
    if (!AlignRigid(X, on_rays, &aligned.R, &aligned.t)) continue;
    scored.emplace_back(ReprojectionSquared(aligned, X, p.normalised), aligned);
  }
  if (scored.empty()) {
    *failure = "rpnp: every root gave a degenerate pose";
    return 0;
  }
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  for (const auto& [error, pose] : scored) poses->push_back(pose);
  return static_cast<int>(poses->size());
}

}  // namespace imav::pnp
