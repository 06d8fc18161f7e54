#include "imav_calibrate/bundle.h"

#include "imav_common/so3.h"

#include <ceres/ceres.h>

#include <Eigen/Core>
#include <cmath>
#include <iomanip>
#include <limits>
#include <memory>
#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>
#include <sstream>
#include <stdexcept>

namespace imav::calibrate {
namespace {

constexpr int kIntrinsics = 8;  // fx fy cx cy k1 k2 p1 p2
constexpr int kMount = 2;       // roll, pitch of front_camera_link in base_link
constexpr int kPose = 6;        // x y z roll pitch yaw of base_link in the world
constexpr double kRadToDeg = 180.0 / M_PI;

CameraModel WithIntrinsics(const CameraModel& base, const double* q) {
  CameraModel c = base;
  c.K << q[0], 0.0, q[2], 0.0, q[1], q[3], 0.0, 0.0, 1.0;
  c.D = {q[4], q[5], q[6], q[7], base.D[4]};
  return c;
}

CameraMount WithMount(const CameraMount& base, const double* m) {
  CameraMount out = base;
  out.base_to_camera_link.linear() = base.base_to_camera_link.linear() * RotationFromRpy(m[0], m[1], 0.0);
  return out;
}

Eigen::Isometry3d WorldFromBase(const double* pose) {
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  t.linear() = BodyRotation(pose[3], pose[4], pose[5]);
  t.translation() << pose[0], pose[1], pose[2];
  return t;
}

// One corner's reprojection error over its sigma, through the stack's own camera model
// (imav_common): differentiated numerically, so that the lens model exists once.
// With a rolling shutter, the corner's row was read `dt` from the frame's stamp, when the body had
// turned by its angular velocity and moved by its velocity (both body-frame, constant over a frame).
struct Reprojection {
  const CameraModel* nominal;
  const CameraMount* nominal_mount;
  CornerObservation obs;
  Eigen::Vector3d angular_velocity, velocity;

  bool operator()(const double* intrinsics, const double* mount, const double* pose, const double* readout,
                  double* residual) const {
    const CameraModel camera = WithIntrinsics(*nominal, intrinsics);
    const double dt = (obs.px.y() / std::max(1, camera.height - 1) - 0.5) * readout[0];
    Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
    moved.linear() = Exp(angular_velocity * dt);
    moved.translation() = velocity * dt;
    const Eigen::Isometry3d world_from_optical =
        WorldFromBase(pose) * moved * WithMount(*nominal_mount, mount).BaseToOptical();
    Eigen::Vector2d px;
    if (!camera.Project(world_from_optical.inverse() * obs.world, &px)) return false;
    residual[0] = (px.x() - obs.px.x()) / obs.sigma_px;
    residual[1] = (px.y() - obs.px.y()) / obs.sigma_px;
    return true;
  }
};

struct AttitudePrior {
  double roll, pitch, sigma;
  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    residual[0] = (pose[3] - roll) / sigma;
    residual[1] = (pose[4] - pitch) / sigma;
    return true;
  }
};

// A weak prior on the intrinsics, around the nominal lens: what any lens of this camera model is
// (focal lengths within 5 %, principal point within 40 px, distortion within a few tenths). It
// keeps a flight of too few or too similar views from wandering into a degenerate lens, and moves
// a well-observed fit by a negligible share (the data's sigmas are ~1 px on a prior of 28-40 px).
struct IntrinsicsPrior {
  std::array<double, kIntrinsics> nominal, sigma;
  template <typename T>
  bool operator()(const T* q, T* residual) const {
    for (int i = 0; i < kIntrinsics; ++i) residual[i] = (q[i] - nominal[i]) / sigma[i];
    return true;
  }
};

// The readout around its start (0: a global shutter) with a wide sigma: the frames' motion decides.
struct ReadoutPrior {
  double start, sigma;
  template <typename T>
  bool operator()(const T* readout, T* residual) const {
    residual[0] = (readout[0] - start) / sigma;
    return true;
  }
};

// A frame's body pose from its corners alone, with the nominal lens.
bool InitialPose(const CameraModel& camera, const CameraMount& mount, const CalibrationFrame& f, double* pose) {
  Eigen::Isometry3d world_from_optical;
  if (!SolveFramePose(camera, f, &world_from_optical)) return false;
  const Eigen::Isometry3d world_from_base = world_from_optical * mount.BaseToOptical().inverse();
  const Eigen::Vector3d a = BodyAngles(world_from_base.linear());
  pose[0] = world_from_base.translation().x();
  pose[1] = world_from_base.translation().y();
  pose[2] = world_from_base.translation().z();
  pose[3] = a[0];
  pose[4] = a[1];
  pose[5] = a[2];
  return std::isfinite(pose[0]) && std::isfinite(pose[5]);
}

struct Problem {
  std::vector<CalibrationFrame> frames;
  std::vector<std::array<double, kPose>> poses;
  std::array<double, kIntrinsics> intrinsics{};
  std::array<double, kMount> mount{};
  double readout = 0.0;
};

// Reprojection RMS per coordinate (pixels) of each frame, and over all.
double RmsPx(const Problem& p, const CameraModel& nominal, const CameraMount& nominal_mount,
             std::vector<double>* per_frame) {
  double all = 0.0;
  int n = 0;
  if (per_frame) per_frame->assign(p.frames.size(), 0.0);
  for (size_t i = 0; i < p.frames.size(); ++i) {
    double sum = 0.0;
    int k = 0;
    for (const auto& c : p.frames[i].corners) {
      Reprojection r{&nominal, &nominal_mount, c, p.frames[i].angular_velocity, p.frames[i].velocity};
      double res[2];
      if (!r(p.intrinsics.data(), p.mount.data(), p.poses[i].data(), &p.readout, res)) {
        sum += 1e12;  // behind the camera
        ++k;
        continue;
      }
      sum += c.sigma_px * c.sigma_px * (res[0] * res[0] + res[1] * res[1]);
      k += 2;
    }
    all += sum;
    n += k;
    if (per_frame) (*per_frame)[i] = std::sqrt(sum / std::max(k, 1));
  }
  return std::sqrt(all / std::max(n, 1));
}

void Solve(Problem* p, const CameraModel& nominal, const CameraMount& nominal_mount, const CalibrationOptions& o,
           bool free_camera, ceres::Problem* problem) {
  for (size_t i = 0; i < p->frames.size(); ++i) {
    const CalibrationFrame& f = p->frames[i];
    for (const auto& c : f.corners) {
      auto* cost = new ceres::NumericDiffCostFunction<Reprojection, ceres::CENTRAL, 2, kIntrinsics, kMount, kPose, 1>(
          new Reprojection{&nominal, &nominal_mount, c, f.angular_velocity, f.velocity});
      problem->AddResidualBlock(cost, new ceres::HuberLoss(o.huber_sigmas), p->intrinsics.data(), p->mount.data(),
                                p->poses[i].data(), &p->readout);
    }
    if (f.attitude_sigma > 0.0) {
      problem->AddResidualBlock(new ceres::AutoDiffCostFunction<AttitudePrior, 2, kPose>(
                                    new AttitudePrior{f.roll, f.pitch, f.attitude_sigma}),
                                nullptr, p->poses[i].data());
    }
  }
  IntrinsicsPrior prior;
  prior.nominal = {nominal.K(0, 0), nominal.K(1, 1), nominal.K(0, 2), nominal.K(1, 2),
                   nominal.D[0],    nominal.D[1],    nominal.D[2],    nominal.D[3]};
  prior.sigma = {0.05 * nominal.K(0, 0), 0.05 * nominal.K(1, 1), 40.0, 40.0, 0.2, 0.2, 0.05, 0.05};
  problem->AddResidualBlock(new ceres::AutoDiffCostFunction<IntrinsicsPrior, kIntrinsics, kIntrinsics>(
                                new IntrinsicsPrior(prior)),
                            nullptr, p->intrinsics.data());
  problem->AddResidualBlock(new ceres::AutoDiffCostFunction<ReadoutPrior, 1, 1>(new ReadoutPrior{o.readout, o.readout_prior_sigma}),
                            nullptr, &p->readout);
  if (!free_camera) {
    problem->SetParameterBlockConstant(p->intrinsics.data());
    problem->SetParameterBlockConstant(p->mount.data());
    problem->SetParameterBlockConstant(&p->readout);
  } else {
    if (!o.estimate_readout) problem->SetParameterBlockConstant(&p->readout);
    if (!o.estimate_distortion) {
      problem->SetManifold(p->intrinsics.data(), new ceres::SubsetManifold(kIntrinsics, {4, 5, 6, 7}));
    }
    if (!o.estimate_mount) problem->SetParameterBlockConstant(p->mount.data());
  }
  ceres::Solver::Options so;
  so.linear_solver_type = ceres::DENSE_SCHUR;
  so.max_num_iterations = o.max_iterations;
  so.function_tolerance = 1e-12;
  so.gradient_tolerance = 1e-12;
  so.parameter_tolerance = 1e-12;
  so.num_threads = 1;
  ceres::Solver::Summary summary;
  ceres::Solve(so, problem, &summary);
}

void RequireFrames(const Problem& p, const CalibrationOptions& o) {
  if (p.frames.size() < 3) {
    throw std::invalid_argument("calibration needs at least 3 usable frames with " + std::to_string(o.min_corners) +
                                " corners or more; have " + std::to_string(p.frames.size()));
  }
}

}  // namespace

bool SolveFramePose(const CameraModel& camera, const CalibrationFrame& f, Eigen::Isometry3d* world_from_optical) {
  if (f.corners.size() < 4) return false;
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  for (const auto& c : f.corners) {
    object.emplace_back(c.world.x(), c.world.y(), c.world.z());
    image.emplace_back(c.px.x(), c.px.y());
  }
  cv::Mat k, d(1, 5, CV_64F);
  cv::eigen2cv(camera.K, k);
  for (int i = 0; i < 5; ++i) d.at<double>(i) = camera.D[i];
  cv::Mat rvec, tvec;
  try {
    if (!cv::solvePnP(object, image, k, d, rvec, tvec, false, cv::SOLVEPNP_IPPE)) return false;
    cv::solvePnP(object, image, k, d, rvec, tvec, true, cv::SOLVEPNP_ITERATIVE);
  } catch (const cv::Exception&) {
    return false;
  }
  cv::Mat r;
  cv::Rodrigues(rvec, r);
  Eigen::Matrix3d optical_from_world;
  Eigen::Vector3d t;
  cv::cv2eigen(r, optical_from_world);
  cv::cv2eigen(tvec, t);
  Eigen::Isometry3d ow = Eigen::Isometry3d::Identity();
  ow.linear() = optical_from_world;
  ow.translation() = t;
  *world_from_optical = ow.inverse();
  return world_from_optical->matrix().allFinite();
}

double PnpPositionRms(const CameraModel& camera, const std::vector<CalibrationFrame>& frames,
                      const std::vector<Eigen::Vector3d>& truth, int* used) {
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < frames.size() && i < truth.size(); ++i) {
    Eigen::Isometry3d wo;
    if (!truth[i].allFinite() || !SolveFramePose(camera, frames[i], &wo)) continue;
    sum += (wo.translation() - truth[i]).squaredNorm();
    ++n;
  }
  if (used) *used = n;
  return n ? std::sqrt(sum / n) : std::numeric_limits<double>::quiet_NaN();
}

Eigen::Matrix3d BodyRotation(double roll, double pitch, double yaw) {
  return (Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY()) *
          Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()))
      .toRotationMatrix();
}

Eigen::Vector3d BodyAngles(const Eigen::Matrix3d& r) {
  return {std::atan2(r(2, 1), r(2, 2)), std::asin(std::clamp(-r(2, 0), -1.0, 1.0)), std::atan2(r(1, 0), r(0, 0))};
}

CalibrationResult Calibrate(const CameraModel& nominal, const CameraMount& nominal_mount,
                            const std::vector<CalibrationFrame>& frames, const CalibrationOptions& o) {
  const CalibrationOptions& options = o;
  Problem p;
  CalibrationResult out;
  const bool priors = o.estimate_mount;
  double sigma2 = 0.0;
  int sigmas = 0;
  for (const auto& f : frames) {
    if (static_cast<int>(f.corners.size()) < o.min_corners) {
      ++out.frames_dropped;
      continue;
    }
    for (const auto& c : f.corners) {
      if (!(c.sigma_px > 0.0) || !std::isfinite(c.sigma_px) || !c.px.allFinite() || !c.world.allFinite()) {
        std::ostringstream s;
        s << "frame at t=" << f.stamp << ": a corner with sigma " << c.sigma_px << " px or a non-finite position";
        throw std::invalid_argument(s.str());
      }
    }
    if (priors && !(f.attitude_sigma > 0.0)) {
      throw std::invalid_argument("estimating the mount needs every frame's roll and pitch prior (frame at t=" +
                                  std::to_string(f.stamp) + " has none); or turn estimate_mount off");
    }
    std::array<double, kPose> pose{};
    if (!InitialPose(nominal, nominal_mount, f, pose.data())) {
      ++out.frames_dropped;
      continue;
    }
    p.frames.push_back(f);
    p.poses.push_back(pose);
  }
  p.intrinsics = {nominal.K(0, 0), nominal.K(1, 1), nominal.K(0, 2), nominal.K(1, 2),
                  nominal.D[0],    nominal.D[1],    nominal.D[2],    nominal.D[3]};
  p.readout = o.readout;

  // Before: every frame's pose fitted alone with the nominal lens. Frames it cannot explain go.
  RequireFrames(p, o);
  {
    ceres::Problem before;
    Solve(&p, nominal, nominal_mount, o, false, &before);
    std::vector<double> per_frame;
    RmsPx(p, nominal, nominal_mount, &per_frame);
    Problem kept;
    kept.intrinsics = p.intrinsics;
    kept.mount = p.mount;
    kept.readout = p.readout;
    for (size_t i = 0; i < p.frames.size(); ++i) {
      if (per_frame[i] <= o.max_initial_rms_px) {
        kept.frames.push_back(p.frames[i]);
        kept.poses.push_back(p.poses[i]);
      } else {
        ++out.frames_dropped;
      }
    }
    p = std::move(kept);
  }
  const int free_parameters =
      4 + (o.estimate_distortion ? 4 : 0) + (o.estimate_mount ? 2 : 0) + (o.estimate_readout ? 1 : 0);
  RequireFrames(p, o);
  out.rms_before_px = RmsPx(p, nominal, nominal_mount, nullptr);

  ceres::Problem problem;
  Solve(&p, nominal, nominal_mount, o, true, &problem);
  out.rms_after_px = RmsPx(p, nominal, nominal_mount, nullptr);
  out.frames_used = static_cast<int>(p.frames.size());
  for (const auto& f : p.frames) {
    out.corners_used += static_cast<int>(f.corners.size());
    for (const auto& c : f.corners) {
      sigma2 += c.sigma_px * c.sigma_px;
      ++sigmas;
    }
  }
  out.detector_sigma_rms_px = std::sqrt(sigma2 / std::max(sigmas, 1));

  // The fit's chi2 per degree of freedom: above 1, the detector's sigmas were optimistic, and the
  // parameters' sigmas grow by its root.
  double cost = 0.0;
  ceres::Problem::EvaluateOptions eo;
  problem.Evaluate(eo, &cost, nullptr, nullptr, nullptr);
  const int dof = problem.NumResiduals() - (kPose * out.frames_used + free_parameters);
  out.variance_factor = dof > 0 ? 2.0 * cost / dof : 1.0;
  const double scale = std::max(1.0, out.variance_factor);

  double readout_variance = 0.0;
  Eigen::Matrix<double, kIntrinsics + kMount, kIntrinsics + kMount> cov =
      Eigen::Matrix<double, kIntrinsics + kMount, kIntrinsics + kMount>::Zero();
  {
    ceres::Covariance::Options co;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    ceres::Covariance covariance(co);
    std::vector<std::pair<const double*, const double*>> blocks = {{p.intrinsics.data(), p.intrinsics.data()},
                                                                   {p.intrinsics.data(), p.mount.data()},
                                                                   {p.mount.data(), p.mount.data()},
                                                                   {&p.readout, &p.readout}};
    if (covariance.Compute(blocks, &problem)) {
      covariance.GetCovarianceBlock(&p.readout, &p.readout, &readout_variance);
      readout_variance *= scale;
      double ii[kIntrinsics * kIntrinsics], im[kIntrinsics * kMount], mm[kMount * kMount];
      covariance.GetCovarianceBlock(p.intrinsics.data(), p.intrinsics.data(), ii);
      covariance.GetCovarianceBlock(p.intrinsics.data(), p.mount.data(), im);
      covariance.GetCovarianceBlock(p.mount.data(), p.mount.data(), mm);
      for (int r = 0; r < kIntrinsics; ++r)
        for (int c = 0; c < kIntrinsics; ++c) cov(r, c) = ii[r * kIntrinsics + c];
      for (int r = 0; r < kIntrinsics; ++r)
        for (int c = 0; c < kMount; ++c) cov(r, kIntrinsics + c) = cov(kIntrinsics + c, r) = im[r * kMount + c];
      for (int r = 0; r < kMount; ++r)
        for (int c = 0; c < kMount; ++c) cov(kIntrinsics + r, kIntrinsics + c) = mm[r * kMount + c];
      cov *= scale;
    } else {
      out.weak.push_back("the covariance could not be computed: the problem is rank deficient (fly more varied views)");
    }
  }

  out.camera = WithIntrinsics(nominal, p.intrinsics.data());
  out.mount = WithMount(nominal_mount, p.mount.data());
  const char* names[kIntrinsics + kMount] = {"fx", "fy", "cx", "cy", "k1", "k2", "p1", "p2", "mount_roll_deg",
                                             "mount_pitch_deg"};
  const Eigen::Vector3d nominal_rpy = BodyAngles(nominal_mount.base_to_camera_link.linear());
  for (int i = 0; i < kIntrinsics + kMount; ++i) {
    ParameterEstimate e;
    e.name = names[i];
    if (i < kIntrinsics) {
      const std::array<double, kIntrinsics> n = {nominal.K(0, 0), nominal.K(1, 1), nominal.K(0, 2), nominal.K(1, 2),
                                                 nominal.D[0],    nominal.D[1],    nominal.D[2],    nominal.D[3]};
      e.nominal = n[i];
      e.value = p.intrinsics[i];
      e.sigma = std::sqrt(std::max(0.0, cov(i, i)));
    } else {
      const int m = i - kIntrinsics;
      e.nominal = nominal_rpy[m] * kRadToDeg;
      e.value = BodyAngles(out.mount.base_to_camera_link.linear())[m] * kRadToDeg;
      e.sigma = std::sqrt(std::max(0.0, cov(i, i))) * kRadToDeg;
    }
    out.parameters.push_back(e);
  }
  out.readout = p.readout;
  out.parameters.push_back({"readout_ms", 0.0, 1e3 * p.readout, 1e3 * std::sqrt(std::max(0.0, readout_variance))});
  for (int a = 0; a < kIntrinsics + kMount; ++a) {
    for (int b = a + 1; b < kIntrinsics + kMount; ++b) {
      const double d = std::sqrt(cov(a, a) * cov(b, b));
      if (d > 0.0 && std::abs(cov(a, b) / d) > 0.9) {
        std::ostringstream s;
        s << names[a] << " and " << names[b] << " move together (correlation " << std::fixed << std::setprecision(2)
          << cov(a, b) / d << ")";
        out.weak.push_back(s.str());
      }
    }
  }
  out.weak.push_back("mount yaw: not observable with every frame's yaw free; kept at its nominal value");
  out.well_determined = true;
  for (int i = 0; i < 4; ++i) out.well_determined = out.well_determined && out.parameters[i].sigma > 0.0 &&
                                                    out.parameters[i].sigma <= options.max_sigma_px;
  return out;
}

}  // namespace imav::calibrate
