#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// Stretches of a ground truth whose rotation rate is constant to far below what a driving car
// shows: the pose source was interpolated there (an INS outage, a filled gap), so an estimate's
// error over such frames measures the ground truth as much as the estimate. The KITTI ground
// truth has them: sequence 06 frames 0-11, 00 at 0-13 and three other places, 02 at two.
struct GroundTruthCheckOptions {
  // Change of the per-frame rotation (axis-angle vector, rad) between consecutive frames at or
  // below which the rotation rate counts as constant; between what real and interpolated KITTI
  // frames show (docs/measurements.md, "Ground-truth check thresholds").
  double max_rate_change_rad = 2e-5;
  int min_frames = 6;        // shortest stretch reported, in poses
  double min_step_m = 0.05;  // standing still (constant zero rotation) is not flagged
  // Nothing is flagged unless the median change over the whole ground truth is at least this
  // many times max_rate_change_rad: a smooth ground truth (synthetic drives, filtered ones)
  // turns at constant rates by design; KITTI's medians are far above it.
  double min_median_change_factor = 5.0;

  // Throws InputError on unusable settings.
  void Validate() const;
};

struct FrameRange {
  int first = 0;  // pose indices, inclusive
  int last = 0;
};

std::vector<FrameRange> FindConstantRateStretches(const std::vector<Pose>& gt,
                                                  const GroundTruthCheckOptions& options = {});

// "frames 0-11, 346-362" (empty for none).
std::string FormatFrameRanges(const std::vector<FrameRange>& ranges);

}  // namespace stereovo
