#pragma once

#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo {

// Options of the local (sliding-window) bundle adjustment; config keys "backend.<name>".
struct WindowOptimizerOptions {
  // The window is warm-started (only the newest keyframe is new), so few iterations suffice.
  // Measured, ba mode: 10 + 5 after culling against 4 + 2 gave KITTI 06 ATE 0.041 / 0.039 m and
  // the 200-frame synthetic drive t_err 0.31 / 0.30 %, at 2/3 of the CPU time.
  int max_iterations = 4;
  // Wall-time budget per Ceres solve; <= 0 disables it. When it triggers, the result depends on
  // machine load (summary.hit_time_limit tells); set 0 for bit-reproducible runs.
  double max_solver_time_s = 0.05;
  RobustLoss loss = RobustLoss::kHuber;
  // In sigma units on the whitened residual norm; sqrt(7.815): quadratic inside the 95 % 3-dof
  // chi-square gate, linear beyond.
  double loss_scale = 2.7955;
  // Off by default, by measurement (tests/backend synthetic 8-keyframe windows, 3 seeds): the
  // alignment term re-uses the information of the reprojection term it accompanies and its
  // Gaussian approximation of the triangulated depth is biased for far points. With weight 1.0
  // the worst pose error grew from 0.007 to 0.020-0.030 m and 3-4 % of clean observations failed
  // the chi-square gate (0.1 % without it); weight 0.3 still cost +10-40 %; no case converged
  // better with it, even from 0.3 m / 3 deg / 15 % depth perturbations.
  bool use_alignment_residual = false;
  double alignment_weight = 1.0;
  double alignment_min_disparity_px = 1.0;
  double chi2_threshold = 7.815;       // stereo observations, 95 % with 3 dof
  double chi2_threshold_mono = 5.991;  // monocular observations (u_right < 0), 95 % with 2 dof
  int outlier_rounds = 1;
  int refine_iterations_after_culling = 2;
  int num_threads = 1;
  double min_landmark_depth = 0.1;    // metres; shallower observations are outliers
  double max_landmark_depth = 200.0;  // metres; deeper observations are outliers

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
