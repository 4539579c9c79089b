#include "backend/loop_landmarks.h"

#include <cmath>

#include "backend/loop_closer.h"
#include "backend/loop_keyframes.h"

namespace stereovo {
namespace {

StereoObservation Observation(int keyframe, const LoopKeyframe::Feature& f, double octave_scale) {
  StereoObservation o;
  o.keyframe_id = keyframe;
  o.uvu = Eigen::Vector3d(f.u, f.v, f.u_right_measured);
  o.sigma_px = std::pow(octave_scale, f.octave);
  return o;
}

}  // namespace

std::vector<LoopLandmark> LoopLandmarks(const std::vector<LoopClosure>& loops,
                                        const std::vector<LoopKeyframe>& keyframes,
                                        double octave_scale) {
  std::vector<LoopLandmark> landmarks;
  for (const LoopClosure& loop : loops) {
    const LoopKeyframe& a = keyframes[static_cast<size_t>(loop.keyframe_a)];
    const LoopKeyframe& b = keyframes[static_cast<size_t>(loop.keyframe_b)];
    for (const auto& [ia, ib] : loop.inlier_matches) {
      const LoopKeyframe::Feature& fa = a.features[static_cast<size_t>(ia)];
      const LoopKeyframe::Feature& fb = b.features[static_cast<size_t>(ib)];
      LoopLandmark l;
      l.keyframe_a = loop.keyframe_a;
      l.keyframe_b = loop.keyframe_b;
      l.p_a = Eigen::Vector3d(fa.x, fa.y, fa.z);
      l.in_a = Observation(loop.keyframe_a, fa, octave_scale);
      l.in_b = Observation(loop.keyframe_b, fb, octave_scale);
      landmarks.push_back(l);
    }
  }
  return landmarks;
}

}  // namespace stereovo
