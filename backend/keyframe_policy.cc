#include "backend/keyframe_policy.h"

#include <cmath>

namespace stereovo {

void KeyframePolicy::NewReference(int frame_index) {
  reference_frame_ = frame_index;
  reference_inliers_ = 0;
}

bool KeyframePolicy::NeedKeyframe(int frame_index, const Pose& T_w_c, int inliers,
                                  const Pose& T_w_ref) {
  if (reference_inliers_ == 0) reference_inliers_ = inliers;
  const KeyframeOptions& k = options_;
  const int frames_since = frame_index - reference_frame_;
  const double moved = (T_w_c.translation() - T_w_ref.translation()).norm();
  const bool offset_large = k.every_frame_above_offset_px > 0.0 &&
                            std::abs(disparity_offset_px_) > k.every_frame_above_offset_px;
  const int max_frames_between = offset_large ? 1 : k.max_frames_between;
  return inliers < k.min_tracked || inliers < k.min_tracked_ratio * reference_inliers_ ||
         frames_since >= max_frames_between || moved >= k.max_distance_m;
}

}  // namespace stereovo
