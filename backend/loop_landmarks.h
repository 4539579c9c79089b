#pragma once

#include <vector>

#include <Eigen/Core>

#include "backend/window_problem.h"

namespace stereovo {

struct LoopClosure;   // backend/loop_closer.h
struct LoopKeyframe;  // backend/loop_keyframes.h

// A loop's inlier match as a landmark that both of its keyframes observe: keyframe a's stereo
// point and its two measurements (a's and b's), for the batch refinement after the pose graph
// (BlockRefinement::Guide). The observations carry the keyframe ids, not yet a landmark id.
struct LoopLandmark {
  int keyframe_a = 0;
  int keyframe_b = 0;
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  // in a's camera frame
  StereoObservation in_a;
  StereoObservation in_b;
};

// The landmarks of every loop's inlier matches, ordered by keyframe_b as `loops` are. The
// measurements are as the camera took them (u_right without the disparity offset correction,
// like the map's), with pixel sigma octave_scale^octave.
std::vector<LoopLandmark> LoopLandmarks(const std::vector<LoopClosure>& loops,
                                        const std::vector<LoopKeyframe>& keyframes,
                                        double octave_scale);

}  // namespace stereovo
