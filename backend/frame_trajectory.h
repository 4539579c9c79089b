#pragma once

#include <cstddef>
#include <vector>

#include "backend/window_map.h"
#include "core/geometry/se3.h"

namespace stereovo {

// The pose of every processed frame, each held relative to its reference keyframe (the newest
// when it was recorded), so that what refines the keyframe carries over to the frame.
class FrameTrajectory {
 public:
  size_t size() const { return frames_.size(); }
  // Appends a frame at T_w_c, relative to the newest keyframe of `map` (absolute while the map
  // has no keyframe).
  void Append(const Pose& T_w_c, const WindowMap& map);
  // The newest frame became keyframe k: from now on it is where that keyframe is.
  void MakeNewestKeyframe(int k);
  Pose T_w_c(size_t frame, const WindowMap& map) const;
  std::vector<Pose> Poses(const WindowMap& map) const;

 private:
  struct Frame {
    int keyframe = -1;  // reference keyframe, -1 before the first keyframe exists
    Pose T_kf_c = Pose::Identity();
    Pose T_w_c_fallback = Pose::Identity();  // used when keyframe < 0
  };
  std::vector<Frame> frames_;
};

}  // namespace stereovo
