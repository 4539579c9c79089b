#include "backend/keyframe_policy.h"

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
  return inliers < k.min_tracked || inliers < k.min_tracked_ratio * reference_inliers_ ||
         frames_since >= k.max_frames_between || moved >= k.max_distance_m;
}

}  // namespace stereovo
