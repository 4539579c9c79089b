#pragma once

#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo {

// Options of the local (sliding-window) bundle adjustment; config keys "backend.<name>".
struct WindowOptimizerOptions {
  // The window is warm-started (only the newest keyframe is new), so few iterations suffice:
  // 4 + 2 after culling is as accurate as 10 + 5, for less CPU (docs/measurements.md, "Window
  // solve iterations").
  int max_iterations = 4;
  // Wall-time budget per Ceres solve; <= 0 disables it. When it triggers, the result depends on
  // machine load (summary.hit_time_limit tells); set 0 for bit-reproducible runs.
  double max_solver_time_s = 0.05;
  RobustLoss loss = RobustLoss::kHuber;
  // In sigma units on the whitened residual norm; sqrt(7.815): quadratic inside the 95 % 3-dof
  // chi-square gate, linear beyond.
  double loss_scale = 2.7955;
  // Off by default, by measurement on synthetic windows (docs/measurements.md, "Alignment
  // residual in a window solve"): the alignment term re-uses the information of the
  // reprojection term it accompanies and its Gaussian approximation of the triangulated depth is
  // biased for far points. OdometryOptions turns it on at half weight.
  bool use_alignment_residual = false;
  double alignment_weight = 1.0;
  double alignment_min_disparity_px = 1.0;
  double chi2_threshold = 7.815;       // stereo observations, 95 % with 3 dof
  double chi2_threshold_mono = 5.991;  // monocular observations (u_right < 0), 95 % with 2 dof
  int outlier_rounds = 1;
  int refine_iterations_after_culling = 2;
  int num_threads = 1;
  double min_landmark_depth = 0.1;  // metres; shallower observations are outliers
  // Metres; deeper observations are outliers. 1000: beyond any matched point (stereo matching
  // stops at stereo.min_disparity_px, 388 m on KITTI); a far point's bearing still holds the
  // rotation. At 200 m the highway replay lost its far field: ba t_err 1.20 % against 0.86 %
  // (docs/measurements.md, "Disparity offset self-calibration").
  double max_landmark_depth = 1000.0;
  // Landmarks as (pixel, disparity) in their host keyframe instead of world points
  // (backend/host_disparity_landmark.h), so that the disparity offset moves their depths with it.
  bool host_disparity_landmarks = false;
  // The third residual of a stereo observation: the disparity with sigma_d = disparity_sigma_ratio
  // x the keypoint's sigma, or the right image's column (backend/disparity_residual.h).
  StereoResidual stereo_residual = StereoResidual::kDisparity;
  double disparity_sigma_ratio = 1.0;

  // Throws InputError naming the config key of the first bad value.
  void Validate() const;
};

using WindowSolveSummary = BundleSummary;

// Jointly refines the non-fixed keyframe poses and the landmarks of `problem` from its stereo
// (and monocular) observations, flags outliers (observation.outlier = true) and writes the result
// back. Fixed keyframes are the gauge; when none of the observed keyframes is fixed the first one
// is held constant. Observations already flagged are ignored. On failure (summary.usable ==
// false) the problem is left unchanged. Throws InputError when the options are invalid.
WindowSolveSummary Optimize(const StereoCamera& camera, const WindowOptimizerOptions& options,
                            WindowProblem* problem);

}  // namespace stereovo
