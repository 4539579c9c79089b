#include "core/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace stereovo {

namespace {

std::vector<Eigen::Vector3d> Positions(const std::vector<Pose>& poses) {
  std::vector<Eigen::Vector3d> out;
  out.reserve(poses.size());
  for (const Pose& T : poses) out.push_back(T.translation());
  return out;
}

void CheckSizes(const std::vector<Pose>& gt, const std::vector<Pose>& est, const char* what) {
  if (gt.empty()) throw InputError(std::string(what) + ": no poses");
  if (gt.size() != est.size()) {
    throw InputError(std::string(what) + ": " + std::to_string(gt.size()) +
                     " ground-truth poses but " + std::to_string(est.size()) + " estimated poses");
  }
}

// Pose of `b` relative to `a` with general 4x4 inverses, like the KITTI metric, so that the
// matrices read from a file are used as they are.
Eigen::Matrix4d Relative(const Pose& a, const Pose& b) { return a.matrix().inverse() * b.matrix(); }

// Angle of a rotation matrix from both its symmetric and antisymmetric parts: unlike acos of the
// trace alone it stays accurate near zero, so that identical trajectories give 0, not 1e-8.
double AccurateRotationAngle(const Eigen::Matrix3d& R) {
  const Eigen::Vector3d axis(R(2, 1) - R(1, 2), R(0, 2) - R(2, 0), R(1, 0) - R(0, 1));
  return std::atan2(0.5 * axis.norm(), 0.5 * (R.trace() - 1.0));
}

}  // namespace

Pose AlignRigid(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt) {
  if (est.empty() || est.size() != gt.size()) {
    throw InputError("rigid alignment needs the same non-zero number of points on both sides");
  }
  const Eigen::Index n = static_cast<Eigen::Index>(est.size());
  Eigen::Matrix3Xd src(3, n);
  Eigen::Matrix3Xd dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = est[i];
    dst.col(i) = gt[i];
  }
  Pose T = Pose::Identity();
  T.matrix() = Eigen::umeyama(src, dst, /*with_scaling=*/false);
  return T;
}

AteResult ComputeAte(const std::vector<Pose>& gt, const std::vector<Pose>& est) {
  CheckSizes(gt, est, "ATE");
  const std::vector<Eigen::Vector3d> p_gt = Positions(gt);
  const std::vector<Eigen::Vector3d> p_est = Positions(est);
  AteResult result;
  result.T_gt_est = AlignRigid(p_est, p_gt);
  double sum_sq = 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < p_gt.size(); ++i) {
    const double e = (result.T_gt_est * p_est[i] - p_gt[i]).norm();
    sum_sq += e * e;
    sum += e;
    result.max_m = std::max(result.max_m, e);
  }
  const double n = static_cast<double>(p_gt.size());
  result.rmse_m = std::sqrt(sum_sq / n);
  result.mean_m = sum / n;
  return result;
}

RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est) {
  CheckSizes(gt, est, "RPE");
  RpeResult result;
  double trans_sq = 0.0;
  double rot_sq = 0.0;
  for (size_t i = 0; i + 1 < gt.size(); ++i) {
    const Eigen::Matrix4d error =
        Relative(est[i], est[i + 1]).inverse() * Relative(gt[i], gt[i + 1]);
    const double t = error.block<3, 1>(0, 3).norm();
    const double r = AccurateRotationAngle(error.block<3, 3>(0, 0));
    trans_sq += t * t;
    rot_sq += r * r;
    ++result.pairs;
  }
  if (result.pairs > 0) {
    result.trans_rmse_m = std::sqrt(trans_sq / result.pairs);
    result.rot_rmse_deg = std::sqrt(rot_sq / result.pairs) * 180.0 / M_PI;
  }
  return result;
}

TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const EvaluationOptions& options) {
  options.Validate();
  CheckSizes(gt, est, "trajectory evaluation");
  TrajectoryEvaluation ev;
  ev.frames = static_cast<int>(gt.size());
  ev.path_length_m = TrajectoryDistances(gt).back();
  ev.kitti = EvaluateKittiMetric(gt, est, options.kitti);
  ev.ate = ComputeAte(gt, est);
  ev.rpe = ComputeRpe(gt, est);
  const Eigen::Vector3d end_gt = Relative(gt.front(), gt.back()).block<3, 1>(0, 3);
  const Eigen::Vector3d end_est = Relative(est.front(), est.back()).block<3, 1>(0, 3);
  ev.endpoint_error_m = (end_est - end_gt).norm();
  ev.drift_pct = ev.path_length_m > 0.0 ? ev.endpoint_error_m / ev.path_length_m * 100.0
                                        : std::numeric_limits<double>::quiet_NaN();
  return ev;
}

KittiMetricResult PoolKittiMetric(const std::vector<TrajectoryEvaluation>& evaluations,
                                  const EvaluationOptions& options) {
  std::vector<KittiMetricResult> results;
  results.reserve(evaluations.size());
  for (const TrajectoryEvaluation& ev : evaluations) results.push_back(ev.kitti);
  return PoolKittiResults(results, options.kitti);
}

}  // namespace stereovo
