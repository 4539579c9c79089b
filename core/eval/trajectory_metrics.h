#pragma once

#include <vector>

#include "core/eval/kitti_metric.h"
#include "core/geometry/se3.h"

namespace stereovo {

struct EvaluationOptions {
  KittiMetricOptions kitti;

  // Throws InputError on unusable settings.
  void Validate() const { kitti.Validate(); }
};

// Absolute trajectory error after the rigid (rotation + translation, no scale) Umeyama alignment
// of the estimated positions onto the ground-truth positions.
struct AteResult {
  Pose T_gt_est = Pose::Identity();  // maps estimated positions onto ground truth
  double rmse_m = 0.0;
  double mean_m = 0.0;
  double max_m = 0.0;
};

// Relative pose error between consecutive frames (delta of one frame).
struct RpeResult {
  int pairs = 0;
  double trans_rmse_m = 0.0;  // 0 when there are no pairs
  double rot_rmse_deg = 0.0;
};

struct TrajectoryEvaluation {
  int frames = 0;
  double path_length_m = 0.0;  // ground truth
  KittiMetricResult kitti;
  AteResult ate;
  RpeResult rpe;
  // |t_est_last - t_gt_last| with both trajectories expressed relative to their first pose.
  double endpoint_error_m = 0.0;
  double drift_pct = 0.0;  // endpoint error / path length x 100; NaN for a zero-length path
};

// Least-squares rigid alignment (Umeyama without scale): returns T minimizing
// sum |gt_i - T * est_i|^2. Needs at least one point; fewer than three non-collinear points leave
// the rotation about the degenerate directions arbitrary but the residual is still minimal.
Pose AlignRigid(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt);

AteResult ComputeAte(const std::vector<Pose>& gt, const std::vector<Pose>& est);
RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est);

// All metrics of one estimate. Requires gt.size() == est.size() >= 1; throws InputError otherwise
// (callers that know the file names should check first to give a better message).
TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const EvaluationOptions& options);

// KITTI metric pooled over all segments of several sequences (the leaderboard average).
KittiMetricResult PoolKittiMetric(const std::vector<TrajectoryEvaluation>& evaluations,
                                  const EvaluationOptions& options);

}  // namespace stereovo
