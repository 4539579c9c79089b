#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// How the per-segment arithmetic is carried out. The official devkit (evaluate_odometry.cpp)
// keeps the poses in double but the distances, the segment lengths and the per-segment errors in
// float; the rotation error in particular is acos of a float, which is quantized to about
// 3.5e-4 rad near zero. kDevkitFloat repeats those conversions so that the numbers match the
// devkit's; kDouble does everything in double (useful for analytic checks).
enum class KittiPrecision { kDevkitFloat, kDouble };

struct KittiMetricOptions {
  std::vector<double> lengths_m = {100, 200, 300, 400, 500, 600, 700, 800};
  int step_frames = 10;  // a segment starts every step_frames frames
  KittiPrecision precision = KittiPrecision::kDevkitFloat;

  // Throws InputError: no lengths, a length that is not positive and finite, a repeated length,
  // or step_frames < 1.
  void Validate() const;
};

// One devkit segment: from first_frame to the first frame whose ground-truth distance along the
// path exceeds the start's by more than length_m.
struct KittiSegmentError {
  int first_frame = 0;
  int last_frame = 0;
  double length_m = 0.0;
  double t_err = 0.0;  // translation error / length (ratio; x100 for %)
  double r_err = 0.0;  // rotation error / length (rad/m)
};

struct KittiLengthError {
  double length_m = 0.0;
  int segments = 0;
  double t_err = 0.0;  // mean ratio; NaN without segments
  double r_err = 0.0;  // mean rad/m; NaN without segments
};

struct KittiMetricResult {
  std::vector<KittiSegmentError> segments;   // kept so that callers can pool sequences
  std::vector<KittiLengthError> per_length;  // in the order of the options' lengths
  double t_err = 0.0;  // mean over all segments of t_err (ratio); NaN without segments
  double r_err = 0.0;  // mean over all segments of r_err (rad/m); NaN without segments

  int segment_count() const { return static_cast<int>(segments.size()); }
  double t_err_pct() const { return t_err * 100.0; }
  double r_err_deg_per_100m() const;
};

// Devkit trajectoryDistances: dist[0] = 0, dist[i] = dist[i-1] + |p_i - p_{i-1}|, in double (the
// segment search under kDevkitFloat uses its own float copy).
std::vector<double> TrajectoryDistances(const std::vector<Pose>& poses);

// Devkit lastFrameFromSegmentLength: the first i >= first with dist[i] > dist[first] + length,
// or -1 when the path ends first.
int LastFrameFromSegmentLength(const std::vector<double>& dist, int first, double length);

// Devkit calcSequenceErrors. Poses are used as general 4x4 matrices (inverted with a general
// inverse), as the devkit does with the matrices as read. Requires gt.size() == est.size().
std::vector<KittiSegmentError> ComputeKittiSegmentErrors(const std::vector<Pose>& gt,
                                                         const std::vector<Pose>& est,
                                                         const KittiMetricOptions& options);

// Means over all segments and per length (sums in float under kDevkitFloat, as the devkit's
// saveStats does). Segments whose length is not one of `lengths_m` count only in the overall
// means.
KittiMetricResult SummarizeKittiSegments(std::vector<KittiSegmentError> segments,
                                         const std::vector<double>& lengths_m,
                                         KittiPrecision precision);

// ComputeKittiSegmentErrors followed by SummarizeKittiSegments.
KittiMetricResult EvaluateKittiMetric(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                      const KittiMetricOptions& options);

// Pools the segments of several sequences, as the KITTI leaderboard averages over all segments of
// all sequences (not the mean of the per-sequence means).
KittiMetricResult PoolKittiResults(const std::vector<KittiMetricResult>& results,
                                   const KittiMetricOptions& options);

}  // namespace stereovo
