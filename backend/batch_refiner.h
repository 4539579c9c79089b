#pragma once

#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/bundle_options.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"

namespace stereovo {

// Options of the whole-run refinement; config keys "backend.batch.<name>". No time budget: the
// result is bit-reproducible with num_threads = 1.
struct BatchRefinerOptions {
  // Not warm-started like the window: up to 100 iterations and 20 after culling. Landmarks up to
  // 200 m.
  BundleOptions bundle{/*max_iterations=*/100, /*refine_iterations_after_culling=*/20,
                       /*max_landmark_depth=*/200.0};
  // The run is refined in blocks of block_keyframes free keyframes as they leave the window, so
  // that memory does not grow with the drive (backend/block_refinement.h): each block also holds
  // the block_overlap keyframes before it, fixed, and leaves its last block_overlap keyframes to
  // the next block. 0: one problem over the whole run at its end.
  int block_keyframes = 150;
  int block_overlap = 10;
  // A block with up to this many free keyframes is solved with DENSE_SCHUR, a larger one with
  // SPARSE_SCHUR: dense was faster on 150- and 300-keyframe blocks with the same result; its
  // reduced camera matrix grows with the square of the keyframes (docs/measurements.md, "Dense
  // or sparse Schur").
  int dense_schur_max_keyframes = 300;

  void Validate() const;  // throws OptionError naming the first bad field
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
