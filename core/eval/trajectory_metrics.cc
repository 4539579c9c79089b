#include "core/eval/trajectory_metrics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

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

namespace {

Eigen::Matrix4d Umeyama(const std::vector<Eigen::Vector3d>& est,
                        const std::vector<Eigen::Vector3d>& gt, bool with_scaling) {
  if (est.empty() || est.size() != gt.size()) {
    throw InputError("trajectory alignment needs the same non-zero number of points on both sides");
  }
  const Eigen::Index n = static_cast<Eigen::Index>(est.size());
  Eigen::Matrix3Xd src(3, n);
  Eigen::Matrix3Xd dst(3, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    src.col(i) = est[i];
    dst.col(i) = gt[i];
  }
  return Eigen::umeyama(src, dst, with_scaling);
}

}  // namespace

Pose AlignRigid(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt) {
  Pose T = Pose::Identity();
  T.matrix() = Umeyama(est, gt, /*with_scaling=*/false);
  return T;
}

Pose AlignSimilarity(const std::vector<Eigen::Vector3d>& est,
                     const std::vector<Eigen::Vector3d>& gt, double* scale) {
  const Eigen::Matrix4d M = Umeyama(est, gt, /*with_scaling=*/true);
  // The top-left block is scale * R with det(R) = 1. All estimated points at one place give
  // scale 0: nothing to align then but the translation.
  const double s = std::cbrt(M.block<3, 3>(0, 0).determinant());
  Pose T = Pose::Identity();
  if (s > 0.0) T.linear() = M.block<3, 3>(0, 0) / s;
  T.translation() = M.block<3, 1>(0, 3);
  *scale = s;
  return T;
}

AteResult ComputeAte(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                     TrajectoryAlignment alignment) {
  CheckSizes(gt, est, "ATE");
  const std::vector<Eigen::Vector3d> p_gt = Positions(gt);
  const std::vector<Eigen::Vector3d> p_est = Positions(est);
  AteResult result;
  result.alignment = alignment;
  switch (alignment) {
    case TrajectoryAlignment::kSe3:
      result.T_gt_est = AlignRigid(p_est, p_gt);
      break;
    case TrajectoryAlignment::kSim3:
      result.T_gt_est = AlignSimilarity(p_est, p_gt, &result.scale);
      break;
    case TrajectoryAlignment::kNone:
      // gt_0 * est_0^-1 with a general inverse, like Relative(): the position error of pose i is
      // then that of est_0^-1 est_i against gt_0^-1 gt_i.
      result.T_gt_est.matrix() = gt.front().matrix() * est.front().matrix().inverse();
      break;
  }
  double sum_sq = 0.0;
  double sum = 0.0;
  for (size_t i = 0; i < p_gt.size(); ++i) {
    const Eigen::Vector3d aligned =
        alignment == TrajectoryAlignment::kSim3
            ? Eigen::Vector3d(result.scale * (result.T_gt_est.linear() * p_est[i]) +
                              result.T_gt_est.translation())
            : Eigen::Vector3d(result.T_gt_est * p_est[i]);
    const double e = (aligned - p_gt[i]).norm();
    sum_sq += e * e;
    sum += e;
    result.max_m = std::max(result.max_m, e);
  }
  const double n = static_cast<double>(p_gt.size());
  result.rmse_m = std::sqrt(sum_sq / n);
  result.mean_m = sum / n;
  return result;
}

namespace {

// Consecutive pairs along a non-decreasing coordinate (path length, time): from index 0, each
// pair ends at the first index at least `delta` further on, where the next one starts.
template <typename T>
PosePairs ConsecutivePairs(const std::vector<T>& along, T delta) {
  PosePairs pairs;
  int first = 0;
  for (int j = 1; j < static_cast<int>(along.size()); ++j) {
    if (along[j] - along[first] >= delta) {
      pairs.emplace_back(first, j);
      first = j;
    }
  }
  return pairs;
}

}  // namespace

PosePairs RpePairsByPath(const std::vector<Pose>& gt, double delta_m) {
  return ConsecutivePairs(TrajectoryDistances(gt), delta_m);
}

PosePairs RpePairsByTime(const std::vector<int64_t>& times_ns, double delta_s) {
  return ConsecutivePairs(times_ns, static_cast<int64_t>(std::llround(delta_s * 1e9)));
}

RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                     const PosePairs& pairs) {
  CheckSizes(gt, est, "RPE");
  RpeResult result;
  double trans_sq = 0.0;
  double rot_sq = 0.0;
  const int n = static_cast<int>(gt.size());
  for (const auto& [i, j] : pairs) {
    if (i < 0 || j < 0 || i >= n || j >= n) throw InputError("RPE: pose pair out of range");
    const Eigen::Matrix4d error = Relative(est[i], est[j]).inverse() * Relative(gt[i], gt[j]);
    const double t = error.block<3, 1>(0, 3).norm();
    const double r = AccurateRotationAngle(error.block<3, 3>(0, 0));
    trans_sq += t * t;
    rot_sq += r * r;
    ++result.pairs;
  }
  if (result.pairs > 0) {
    result.trans_rmse_m = std::sqrt(trans_sq / result.pairs);
    result.rot_rmse_deg = std::sqrt(rot_sq / result.pairs) * 180.0 / M_PI;
  } else {
    result.trans_rmse_m = kNaN;
    result.rot_rmse_deg = kNaN;
  }
  return result;
}

RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est) {
  CheckSizes(gt, est, "RPE");
  PosePairs consecutive;
  for (int i = 0; i + 1 < static_cast<int>(gt.size()); ++i) consecutive.emplace_back(i, i + 1);
  RpeResult result = ComputeRpe(gt, est, consecutive);
  if (result.pairs == 0) result.trans_rmse_m = result.rot_rmse_deg = 0.0;
  return result;
}

TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const EvaluationOptions& options) {
  return EvaluateTrajectory(gt, est, {}, options);
}

TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const std::vector<int64_t>& times_ns,
                                        const EvaluationOptions& options) {
  options.Validate();
  CheckSizes(gt, est, "trajectory evaluation");
  if (!times_ns.empty() && times_ns.size() != gt.size()) {
    throw InputError("trajectory evaluation: " + std::to_string(times_ns.size()) +
                     " timestamps for " + std::to_string(gt.size()) + " poses");
  }
  TrajectoryEvaluation ev;
  ev.frames = static_cast<int>(gt.size());
  ev.path_length_m = TrajectoryDistances(gt).back();
  ev.kitti = EvaluateKittiMetric(gt, est, options.kitti);
  ev.ate = ComputeAte(gt, est, options.alignment);
  ev.rpe = ComputeRpe(gt, est);
  ev.rpe_1m = ComputeRpe(gt, est, RpePairsByPath(gt, 1.0));
  ev.rpe_1s = ComputeRpe(gt, est, RpePairsByTime(times_ns, 1.0));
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
