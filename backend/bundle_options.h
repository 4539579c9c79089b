#pragma once

#include "backend/disparity_residual.h"
#include "backend/robust_loss.h"

namespace stereovo {

// The options of a stereo bundle adjustment that the sliding window (WindowOptimizerOptions,
// config keys "backend.<name>") and the whole-run refinement (BatchRefinerOptions,
// "backend.batch.<name>") share. The three whose defaults differ between the two have none here:
// each user gives its own, so that every default is written once.
struct BundleOptions {
  BundleOptions(int max_iterations, int refine_iterations_after_culling, double max_landmark_depth)
      : max_iterations(max_iterations),
        refine_iterations_after_culling(refine_iterations_after_culling),
        max_landmark_depth(max_landmark_depth) {}

  int max_iterations;  // of the first solve
  RobustLoss loss = RobustLoss::kHuber;
  // In sigma units on the whitened residual norm; sqrt(7.815): quadratic inside the 95 % 3-dof
  // chi-square gate, linear beyond.
  double loss_scale = 2.7955;
  // The 3D alignment residual of each stereo observation (StereoAlignmentError), at
  // alignment_weight. Off: it re-uses the information of the reprojection term it accompanies,
  // and its Gaussian approximation of the triangulated depth pulls landmarks towards the camera,
  // which shrinks the trajectory and biases the disparity offset estimate (docs/measurements.md,
  // "Alignment residual in a window solve", "Disparity offset self-calibration", "Batch
  // refinement in blocks").
  bool use_alignment_residual = false;
  double alignment_weight = 0.5;
  double alignment_min_disparity_px = 1.0;  // below this, no alignment residual (depth unusable)
  double chi2_threshold = 7.815;            // stereo observations, 95 % with 3 dof
  double chi2_threshold_mono = 5.991;       // monocular observations (u_right < 0), 95 % with 2 dof
  int outlier_rounds = 1;                   // chi-square culling, each followed by a re-solve
  int refine_iterations_after_culling;      // of each re-solve
  int num_threads = 1;
  double min_landmark_depth = 0.1;  // metres; shallower observations are outliers
  double max_landmark_depth;        // metres; deeper observations are outliers
  // The third residual of a stereo observation: the disparity with sigma_d = disparity_sigma_ratio
  // x the keypoint's sigma, or the right image's column (backend/disparity_residual.h).
  StereoResidual stereo_residual = StereoResidual::kDisparity;
  double disparity_sigma_ratio = 1.0;

  // Whether the solve adds alignment residuals: turned on and with a positive weight.
  bool alignment_used() const { return use_alignment_residual && alignment_weight > 0.0; }
  // Throws OptionError naming the first bad field.
  void Validate() const;
};

}  // namespace stereovo
