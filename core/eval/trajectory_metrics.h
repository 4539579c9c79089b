#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "core/eval/kitti_metric.h"
#include "core/geometry/se3.h"
#include "core/util/enum_names.h"

namespace stereovo {

// How the estimate is placed onto the ground truth for the ATE.
enum class TrajectoryAlignment {
  kSe3,   // Umeyama least squares, rotation and translation
  kSim3,  // Umeyama least squares with scale
  kNone,  // nothing fitted: the first poses are made to coincide (both relative to their first)
};
constexpr std::array<EnumName<TrajectoryAlignment>, 3> EnumNames(TrajectoryAlignment) {
  return {{{TrajectoryAlignment::kSe3, "se3"},
           {TrajectoryAlignment::kSim3, "sim3"},
           {TrajectoryAlignment::kNone, "none"}}};
}

struct EvaluationOptions {
  KittiMetricOptions kitti;
  TrajectoryAlignment alignment = TrajectoryAlignment::kSe3;  // of the ATE only

  // Throws InputError on unusable settings.
  void Validate() const { kitti.Validate(); }
};

// Absolute trajectory error after aligning the estimated positions onto the ground-truth
// positions (by default the rigid Umeyama alignment, no scale).
struct AteResult {
  TrajectoryAlignment alignment = TrajectoryAlignment::kSe3;
  Pose T_gt_est = Pose::Identity();  // with `scale`, maps estimated positions onto ground truth
  double scale = 1.0;                // fitted by kSim3; 1 otherwise
  double rmse_m = 0.0;
  double mean_m = 0.0;
  double max_m = 0.0;
};

// Relative pose error over pairs of poses: per pair the error E = (est_i^-1 est_j)^-1 (gt_i^-1
// gt_j), its translation norm and rotation angle, as evo's RPE with pose relation "translation
// part" and "angle in degrees".
struct RpeResult {
  int pairs = 0;
  double trans_rmse_m = 0.0;  // 0 (1-frame RPE) or NaN (by path or time) when there are no pairs
  double rot_rmse_deg = 0.0;
};

// Index pairs (i, j) of an RPE.
using PosePairs = std::vector<std::pair<int, int>>;

// Consecutive pairs delta_m apart along the ground-truth path: from pose 0, each pair ends at
// the first pose whose path distance from the pair's start is at least delta_m, and the next
// starts there (evo's delta unit "m" without --all_pairs, but starting at pose 0 and measured on
// the ground truth, where evo measures the estimate's path).
PosePairs RpePairsByPath(const std::vector<Pose>& gt, double delta_m);
// The same with times (ns): each pair ends at the first pose at least delta_s after its start.
PosePairs RpePairsByTime(const std::vector<int64_t>& times_ns, double delta_s);

struct TrajectoryEvaluation {
  int frames = 0;
  double path_length_m = 0.0;  // ground truth
  KittiMetricResult kitti;
  AteResult ate;
  RpeResult rpe;     // consecutive poses (delta of one frame)
  RpeResult rpe_1m;  // RpePairsByPath(gt, 1 m); NaN without pairs
  RpeResult rpe_1s;  // RpePairsByTime(times, 1 s); NaN without timestamps or pairs
  // |t_est_last - t_gt_last| with both trajectories expressed relative to their first pose.
  double endpoint_error_m = 0.0;
  double drift_pct = 0.0;  // endpoint error / path length x 100; NaN for a zero-length path
};

// Least-squares rigid alignment (Umeyama without scale): returns T minimizing
// sum |gt_i - T * est_i|^2. Needs at least one point; fewer than three non-collinear points leave
// the rotation about the degenerate directions arbitrary but the residual is still minimal.
Pose AlignRigid(const std::vector<Eigen::Vector3d>& est, const std::vector<Eigen::Vector3d>& gt);
// The same with scale (Umeyama): gt_i ~ scale * T * est_i, with T rigid and scale > 0.
Pose AlignSimilarity(const std::vector<Eigen::Vector3d>& est,
                     const std::vector<Eigen::Vector3d>& gt, double* scale);

AteResult ComputeAte(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                     TrajectoryAlignment alignment = TrajectoryAlignment::kSe3);
// Over consecutive poses; 0 without pairs.
RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est);
// Over the given pairs; NaN without pairs.
RpeResult ComputeRpe(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                     const PosePairs& pairs);

// All metrics of one estimate, pose i of `est` against pose i of `gt`. Requires gt.size() ==
// est.size() >= 1; throws InputError otherwise (callers that know the file names should check
// first to give a better message). `times_ns` (one per pose, or empty when unknown) gives the
// 1-second RPE.
TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const EvaluationOptions& options);
TrajectoryEvaluation EvaluateTrajectory(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                        const std::vector<int64_t>& times_ns,
                                        const EvaluationOptions& options);

// KITTI metric pooled over all segments of several sequences (the leaderboard average).
KittiMetricResult PoolKittiMetric(const std::vector<TrajectoryEvaluation>& evaluations,
                                  const EvaluationOptions& options);

}  // namespace stereovo
