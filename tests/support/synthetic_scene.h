#pragma once

// Synthetic data of the frontend and backend tests, all of it seeded: textured images and a
// pinhole rig for the frontend, a bundle adjustment window with noise and outliers for the
// backend, and the pose errors both measure. (synth/ renders whole sequences.)

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "backend/window_problem.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo::test {

// Blurred uniform noise stretched to [0, 255]: dense, non-repetitive texture with plenty of FAST
// corners and well-conditioned SAD costs.
cv::Mat MakeTexture(cv::Size size, uint64_t seed, double blur_sigma = 1.5);

// The image content moved by `dx` pixels along x (negative: to the left), cropped to `width`
// columns. The source should be wider than `width` by more than |dx| so no border is sampled.
cv::Mat ShiftX(const cv::Mat& src, double dx, int width, int interpolation = cv::INTER_CUBIC);

// A rectified pinhole pair with its principal point at the image centre.
StereoCamera MakeCamera(int width = 640, int height = 360, double f = 500.0, double baseline = 0.5);

// The median of `v` (the upper one for an even count; 0 when empty).
template <typename T>
T Median(std::vector<T> v) {
  if (v.empty()) return T(0);
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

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

// KITTI's rectified camera (1241x376, 0.54 m baseline), the camera of the backend scenes.
StereoCamera TestCamera();
Scene MakeScene(const SceneSpec& spec);

// Position error (metres: of the camera centre) of an estimated T_c_w against the truth.
double PositionError(const Pose& estimate, const Pose& truth);
// Distance (metres) between the translation parts of two poses.
double TranslationError(const Pose& a, const Pose& b);
// Angle (degrees) of the rotation between two poses.
double RotationErrorDeg(const Pose& estimate, const Pose& truth);

// Pose perturbation by `meters` along a random direction and `degrees` about a random axis.
Pose Perturb(const Pose& T, double meters, double degrees, uint32_t seed);

}  // namespace stereovo::test
