#pragma once

#include "backend/odometry_options.h"
#include "core/geometry/se3.h"

namespace stereovo {

// Decides which tracked frames become keyframes, from the reference keyframe they were tracked
// against: too few inliers (absolute, or relative to the first frame tracked against the
// reference), too many frames since it, or too far from it.
class KeyframePolicy {
 public:
  explicit KeyframePolicy(const KeyframeOptions& options) : options_(options) {}

  // Frame `frame_index` became the reference keyframe.
  void NewReference(int frame_index);
  // For frame `frame_index`, tracked at T_w_c with `inliers` inliers against the reference
  // keyframe, now at T_w_ref: whether it becomes a keyframe. The first frame tracked against a
  // reference sets the inlier count that the ratio rule compares later frames with.
  bool NeedKeyframe(int frame_index, const Pose& T_w_c, int inliers, const Pose& T_w_ref);
  // The disparity offset estimated so far (px), for options.every_frame_above_offset_px.
  void SetDisparityOffset(double px) { disparity_offset_px_ = px; }

 private:
  KeyframeOptions options_;
  int reference_frame_ = 0;
  int reference_inliers_ = 0;  // 0 until a frame is tracked against the reference
  double disparity_offset_px_ = 0.0;
};

}  // namespace stereovo
