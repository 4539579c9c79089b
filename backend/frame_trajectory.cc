#include "backend/frame_trajectory.h"

namespace stereovo {

void FrameTrajectory::Append(const Pose& T_w_c, const WindowMap& map) {
  Frame f;
  f.keyframe = map.num_keyframes() - 1;
  if (f.keyframe >= 0) {
    f.T_kf_c = map.keyframe(f.keyframe).T_w_c.inverse() * T_w_c;
  } else {
    f.T_w_c_fallback = T_w_c;
  }
  frames_.push_back(f);
}

void FrameTrajectory::MakeNewestKeyframe(int k) {
  frames_.back().keyframe = k;
  frames_.back().T_kf_c = Pose::Identity();
}

Pose FrameTrajectory::T_w_c(size_t frame, const WindowMap& map) const {
  const Frame& f = frames_[frame];
  if (f.keyframe < 0) return f.T_w_c_fallback;
  return map.keyframe(f.keyframe).T_w_c * f.T_kf_c;
}

std::vector<Pose> FrameTrajectory::Poses(const WindowMap& map) const {
  std::vector<Pose> poses;
  poses.reserve(frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) poses.push_back(T_w_c(i, map));
  return poses;
}

}  // namespace stereovo
