#include "core/eval/ground_truth_check.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace stereovo {

void GroundTruthCheckOptions::Validate() const {
  if (!(max_rate_change_rad >= 0.0 && max_rate_change_rad < 0.1)) {
    throw InputError("ground-truth check: max_rate_change_rad must be in [0, 0.1)");
  }
  if (min_frames < 3) throw InputError("ground-truth check: min_frames must be >= 3");
  if (!(min_step_m >= 0.0)) throw InputError("ground-truth check: min_step_m must be >= 0");
  if (!(min_median_change_factor >= 0.0)) {
    throw InputError("ground-truth check: min_median_change_factor must be >= 0");
  }
}

std::vector<FrameRange> FindConstantRateStretches(const std::vector<Pose>& gt,
                                                  const GroundTruthCheckOptions& options) {
  options.Validate();
  std::vector<FrameRange> out;
  const int n = static_cast<int>(gt.size());
  if (n < options.min_frames) return out;
  // Per-frame motion i -> i + 1: its rotation vector and its length.
  std::vector<Eigen::Vector3d> rate(n - 1);
  std::vector<double> step(n - 1);
  for (int i = 0; i + 1 < n; ++i) {
    const Pose d = gt[i].inverse() * gt[i + 1];
    rate[i] = LogSO3(d.linear());
    step[i] = d.translation().norm();
  }
  // change[k]: how much the rotation rate changes from motion k to motion k + 1.
  std::vector<double> change(n - 2);
  for (int k = 0; k + 1 < n - 1; ++k) change[k] = (rate[k + 1] - rate[k]).norm();
  // A ground truth that is smooth throughout (synthetic, or filtered) has constant rates by
  // design: only stretches that stand out from a jittery rest are flagged.
  std::vector<double> moving;
  for (int k = 0; k + 1 < n - 1; ++k) {
    if (step[k] >= options.min_step_m) moving.push_back(change[k]);
  }
  if (moving.empty()) return out;
  std::nth_element(moving.begin(), moving.begin() + moving.size() / 2, moving.end());
  if (moving[moving.size() / 2] < options.min_median_change_factor * options.max_rate_change_rad) {
    return out;
  }
  // Motion k and k + 1 alike: poses k .. k + 2 lie on one constant-rate arc.
  int run_start = -1;                     // first motion of the current run of alike pairs
  auto close_run = [&](int end_motion) {  // motions run_start .. end_motion are all alike
    const int first = run_start;
    const int last = end_motion + 1;  // the last pose of the final motion
    if (last - first + 1 >= options.min_frames) out.push_back({first, last});
    run_start = -1;
  };
  for (int k = 0; k + 1 < n - 1; ++k) {
    const bool alike = change[k] <= options.max_rate_change_rad && step[k] >= options.min_step_m &&
                       step[k + 1] >= options.min_step_m;
    if (alike && run_start < 0) run_start = k;
    if (!alike && run_start >= 0) close_run(k);
  }
  if (run_start >= 0) close_run(n - 2);
  return out;
}

std::string FormatFrameRanges(const std::vector<FrameRange>& ranges) {
  std::string out;
  for (const FrameRange& r : ranges) {
    out += out.empty() ? "frames " : ", ";
    out += std::to_string(r.first) + "-" + std::to_string(r.last);
  }
  return out;
}

}  // namespace stereovo
