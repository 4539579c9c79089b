#pragma once

#include <cstdint>
#include <random>
#include <vector>

#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo::test {

// A reproducible synthetic stereo scene for the backend tests: a forward trajectory with small
// rotations, landmarks spread over the views, noisy stereo observations with gross outliers and a
// perturbed starting point.
struct SceneSpec {
  int keyframes = 8;
  int landmarks = 400;
  double step_m = 1.0;
  double yaw_step_deg = 1.0;
  double min_depth_m = 3.0;
  double max_depth_m = 60.0;
  double noise_px = 0.5;           // pixel noise at octave 0, grows as 1.2^octave
  int max_octave = 3;              // observation octaves drawn from 0..max_octave
  double outlier_fraction = 0.05;  // gross outliers displaced by 20-50 px
  double pose_noise_m = 0.05;
  double pose_noise_deg = 0.5;
  double landmark_noise_fraction = 0.03;  // of the landmark's depth in its anchor view
  uint32_t seed = 42;
};

struct Scene {
  StereoCamera camera;
  WindowProblem truth;      // true poses and landmarks (observations identical to `initial`)
  WindowProblem initial;    // perturbed poses (except keyframe 0, fixed) and landmarks
  std::vector<bool> gross;  // per observation: a planted outlier
};

// Three draws in a fixed order (function arguments have an unspecified evaluation order, which
// would make the scenes compiler-dependent).
template <typename Distribution>
Eigen::Vector3d Draw3(Distribution* d, std::mt19937* rng) {
  Eigen::Vector3d v;
  for (int i = 0; i < 3; ++i) v[i] = (*d)(*rng);
  return v;
}

StereoCamera TestCamera();
Scene MakeScene(const SceneSpec& spec);

// Position error (metres) and rotation error (degrees) of an estimated T_c_w against the truth.
double PositionError(const Pose& estimate, const Pose& truth);
double RotationErrorDeg(const Pose& estimate, const Pose& truth);

// Pose perturbation by `meters` along a random direction and `degrees` about a random axis.
Pose Perturb(const Pose& T, double meters, double degrees, uint32_t seed);

}  // namespace stereovo::test
