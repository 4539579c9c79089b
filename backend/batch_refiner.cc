#include "backend/batch_refiner.h"

#include <cmath>

#include "backend/bundle_options.h"

namespace stereovo {

void BatchRefinerOptions::Validate() const {
  ValidateBundleOptions(*this, "backend.batch.");
  if (block_keyframes < 0) ThrowConfigError("backend.batch.block_keyframes", "must be >= 0");
  if (block_keyframes > 0 && (block_overlap < 1 || block_overlap >= block_keyframes)) {
    ThrowConfigError("backend.batch.block_overlap",
                     "must be at least 1 and less than backend.batch.block_keyframes");
  }
  if (dense_schur_max_keyframes < 0) {
    ThrowConfigError("backend.batch.dense_schur_max_keyframes", "must be >= 0");
  }
}

BatchRefiner::BatchRefiner(const BatchRefinerOptions& options) : options_(options) {
  options_.Validate();
}

BatchRefineSummary BatchRefiner::Refine(const StereoCamera& camera, WindowProblem* problem) const {
  BundleSettings s = ToBundleSettings(options_);
  s.max_solver_time_s = 0.0;
  s.fix_first_keyframe = true;
  s.dense_schur_max_poses = options_.dense_schur_max_keyframes;
  return SolveBundle(camera, s, problem);
}

}  // namespace stereovo
