#include "imav_pnp/kabsch.h"

#include <Eigen/LU>
#include <Eigen/SVD>

namespace imav::pnp {

bool AlignRigid(const Eigen::Matrix3Xd& src, const Eigen::Matrix3Xd& dst, Eigen::Matrix3d* R,
                Eigen::Vector3d* t) {
  if (src.cols() != dst.cols() || src.cols() < 3 || !src.allFinite() || !dst.allFinite()) return false;
  const Eigen::Vector3d src_mean = src.rowwise().mean();
  const Eigen::Vector3d dst_mean = dst.rowwise().mean();
  const Eigen::Matrix3d H = (dst.colwise() - dst_mean) * (src.colwise() - src_mean).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) D(2, 2) = -1.0;
  *R = svd.matrixU() * D * svd.matrixV().transpose();
  *t = dst_mean - *R * src_mean;
  return R->allFinite() && t->allFinite();
}

}  // namespace imav::pnp
