// Rotations as exp/log of rotation vectors (Rodrigues), the pieces the refinement and the
// covariance need. Convention: Exp(w) rotates by |w| about w / |w|; Hat(w) x = w x x.
#pragma once

#include <Eigen/Core>

namespace imav::pnp {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w);
Eigen::Matrix3d Exp(const Eigen::Vector3d& w);
// The rotation vector of R, |w| in [0, pi]; stable near 0 and near pi.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);
// d Log(Exp(d) R) / d d at d = 0, with w = Log(R): the inverse left Jacobian J_l(w)^-1.
Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& w);
// The nearest rotation (Frobenius) to M, with det = +1.
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M);
// Geodesic angle between two rotations, radians.
double RotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

}  // namespace imav::pnp
