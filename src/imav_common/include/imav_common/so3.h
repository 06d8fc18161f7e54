// Rotations, SO(3): the one implementation the PnP refinement and the EKF share.
//
// Conventions. A rotation vector w (rad) is axis * angle; Exp(w) rotates by |w| about w / |w|
// (right-handed). Hat(w) is the cross-product matrix: Hat(a) * b = a x b. Quaternions are
// Hamilton's with Eigen's storage (q = w + xi + yj + zk, v' = q v q*). Log returns |w| in [0, pi].
//
// Jacobians (Barfoot, "State Estimation for Robotics", sec. 7.1.3), with W = Hat(w), a = |w|:
//   Log(Exp(w) Exp(d)) = w + Jr^-1(w) d + O(|d|^2),   Jr^-1(w) = I + W/2 + c(a) W^2,
//   Log(Exp(d) Exp(w)) = w + Jl^-1(w) d + O(|d|^2),   Jl^-1(w) = Jr^-1(-w) = I - W/2 + c(a) W^2,
//   c(a) = 1/a^2 - (1 + cos a) / (2 a sin a)  (-> 1/12 as a -> 0; finite at a = pi).
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace imav {

Eigen::Matrix3d Hat(const Eigen::Vector3d& w);
// The inverse of Hat on skew-symmetric matrices: the vector of the skew part of M.
Eigen::Vector3d Vee(const Eigen::Matrix3d& M);

// Rodrigues: I + (sin a / a) W + ((1 - cos a) / a^2) W^2, its Taylor series below a = 1e-8.
Eigen::Matrix3d Exp(const Eigen::Vector3d& w);
// (cos(a/2), sin(a/2) w / a), its series (normalised) below a = 1e-8.
Eigen::Quaterniond ExpQ(const Eigen::Vector3d& w);

// The rotation vector of q, of the sign of q with w >= 0 (angle <= pi); accurate near 0 and pi.
Eigen::Vector3d LogQ(const Eigen::Quaterniond& q);
// The rotation vector of R, through its quaternion.
Eigen::Vector3d Log(const Eigen::Matrix3d& R);

// The inverse Jacobians above; the series I +- W/2 + W^2/12 below a = 1e-6.
Eigen::Matrix3d RightJacobianInverse(const Eigen::Vector3d& w);
Eigen::Matrix3d LeftJacobianInverse(const Eigen::Vector3d& w);

// The rotation nearest to M in the Frobenius norm, with det = +1 (SVD).
Eigen::Matrix3d NearestRotation(const Eigen::Matrix3d& M);
// The geodesic angle |Log(A B^T)| between two rotations, rad.
double RotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B);

}  // namespace imav
