#pragma once

#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/bundle_options.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo {

// Options of the local (sliding-window) bundle adjustment; config keys "backend.<name>".
struct WindowOptimizerOptions {
  // The window is warm-started (only the newest keyframe is new), so 4 iterations and 2 after
  // culling suffice: as accurate as 10 + 5, for less CPU (docs/measurements.md, "Window solve
  // iterations"). Landmarks up to 1000 m: beyond any matched point (stereo.min_disparity_px
  // stops at 388 m on KITTI), and a far point's bearing still holds the rotation
  // (docs/measurements.md, "Disparity offset self-calibration").
  BundleOptions bundle{/*max_iterations=*/4, /*refine_iterations_after_culling=*/2,
                       /*max_landmark_depth=*/1000.0};
  // Wall-time budget per Ceres solve; <= 0 disables it. When it triggers, the result depends on
  // machine load (summary.hit_time_limit tells): off, so that runs are bit-reproducible.
  double max_solver_time_s = 0.0;
  // Landmarks as (pixel, disparity) in their host keyframe instead of world points
  // (backend/host_disparity_landmark.h), so that the disparity offset moves their depths with it.
  bool host_disparity_landmarks = false;

  // Throws OptionError naming the first bad field.
  void Validate() const;
};

using WindowSolveSummary = BundleSummary;

// Jointly refines the non-fixed keyframe poses and the landmarks of `problem` from its stereo
// (and monocular) observations, flags outliers (observation.outlier = true) and writes the result
// back. Fixed keyframes are the gauge; when none of the observed keyframes is fixed the first one
// is held constant. Observations already flagged are ignored. On failure (summary.usable ==
// false) the problem is left unchanged. Throws OptionError when the options are invalid.
WindowSolveSummary Optimize(const StereoCamera& camera, const WindowOptimizerOptions& options,
                            WindowProblem* problem);

}  // namespace stereovo
