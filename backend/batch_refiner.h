#pragma once

#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo {

// Options of the whole-run refinement; config keys "backend.batch.<name>". No time budget: the
// result is bit-reproducible with num_threads = 1.
struct BatchRefinerOptions {
  int max_iterations = 100;
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 2.7955;  // sigma units, sqrt(7.815)
  // Off by default, by measurement on synthetic windows (docs/measurements.md, "Alignment
  // residual in a window solve"): the alignment term re-uses the information of the
  // reprojection term it accompanies and its Gaussian approximation of the triangulated depth is
  // biased for far points. OdometryOptions leaves it off too (its weight 0.5 when turned on).
  bool use_alignment_residual = false;
  double alignment_weight = 1.0;
  double alignment_min_disparity_px = 1.0;
  double chi2_threshold = 7.815;
  double chi2_threshold_mono = 5.991;
  int outlier_rounds = 1;
  int refine_iterations_after_culling = 20;
  int num_threads = 1;
  double min_landmark_depth = 0.1;
  double max_landmark_depth = 200.0;
  // As in the window (backend/disparity_residual.h).
  StereoResidual stereo_residual = StereoResidual::kDisparity;
  double disparity_sigma_ratio = 1.0;
  // The run is refined in blocks of block_keyframes free keyframes as they leave the window, so
  // that memory does not grow with the drive (backend/block_refinement.h): each block also holds
  // the block_overlap keyframes before it, fixed, and leaves its last block_overlap keyframes to
  // the next block. 0: one problem over the whole run at its end.
  int block_keyframes = 150;
  int block_overlap = 10;
  // A block with up to this many free keyframes is solved with DENSE_SCHUR, a larger one with
  // SPARSE_SCHUR. On 150- and 300-keyframe blocks dense took 30 % and 24 % less time with the
  // same iterations and result (docs/measurements.md, "Dense or sparse Schur"); its reduced
  // camera matrix grows with the square of the keyframes (26 MB at 300).
  int dense_schur_max_keyframes = 300;

  void Validate() const;  // throws InputError naming "backend.batch.<key>"
};

using BatchRefineSummary = BundleSummary;

// Bundle adjustment over every keyframe and landmark of a run. The first keyframe (vector order)
// is held fixed as the gauge, as are keyframes marked fixed.
class BatchRefiner {
 public:
  explicit BatchRefiner(const BatchRefinerOptions& options);  // validates
  // Refines `problem` in place; on failure (summary.usable == false) leaves it unchanged.
  BatchRefineSummary Refine(const StereoCamera& camera, WindowProblem* problem) const;

 private:
  BatchRefinerOptions options_;
};

}  // namespace stereovo
