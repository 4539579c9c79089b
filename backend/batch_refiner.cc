#include "backend/batch_refiner.h"

#include "core/util/error.h"

namespace stereovo {

void BatchRefinerOptions::Validate() const {
  bundle.Validate();
  if (block_keyframes < 0) ThrowOptionError(&block_keyframes, "must be >= 0");
  if (block_keyframes > 0 && (block_overlap < 1 || block_overlap >= block_keyframes)) {
    ThrowOptionError(&block_overlap, "must be at least 1 and less than {other}", &block_keyframes);
  }
  if (dense_schur_max_keyframes < 0) ThrowOptionError(&dense_schur_max_keyframes, "must be >= 0");
}

BatchRefiner::BatchRefiner(const BatchRefinerOptions& options) : options_(options) {
  options_.Validate();
}

BatchRefineSummary BatchRefiner::Refine(const StereoCamera& camera, WindowProblem* problem) const {
  BundleSolveSettings settings;
  settings.fix_first_keyframe = true;
  settings.dense_schur_max_poses = options_.dense_schur_max_keyframes;
  return SolveBundle(camera, options_.bundle, settings, problem);
}

}  // namespace stereovo
