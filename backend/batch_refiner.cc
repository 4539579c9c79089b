#include "backend/batch_refiner.h"

#include <cmath>

#include "backend/robust_loss.h"
#include "core/config_reader.h"

namespace stereovo {
namespace {

void RequirePositive(const char* key, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    ThrowConfigError(key, "must be a positive number, got " + std::to_string(value));
  }
}

}  // namespace

void BatchRefinerOptions::Validate() const {
  if (max_iterations < 1) ThrowConfigError("backend.batch.max_iterations", "must be at least 1");
  if (!IsKnownLossName(loss)) {
    ThrowConfigError("backend.batch.loss", "must be huber, cauchy or none, got '" + loss + "'");
  }
  RequirePositive("backend.batch.loss_scale", loss_scale);
  if (!(alignment_weight >= 0.0) || !std::isfinite(alignment_weight)) {
    ThrowConfigError("backend.batch.alignment_weight", "must be a non-negative number");
  }
  RequirePositive("backend.batch.alignment_min_disparity_px", alignment_min_disparity_px);
  RequirePositive("backend.batch.chi2_threshold", chi2_threshold);
  RequirePositive("backend.batch.chi2_threshold_mono", chi2_threshold_mono);
  if (outlier_rounds < 0) ThrowConfigError("backend.batch.outlier_rounds", "must be >= 0");
  if (refine_iterations_after_culling < 0) {
    ThrowConfigError("backend.batch.refine_iterations_after_culling", "must be >= 0");
  }
  if (num_threads < 1) ThrowConfigError("backend.batch.num_threads", "must be at least 1");
  RequirePositive("backend.batch.min_landmark_depth", min_landmark_depth);
  RequirePositive("backend.batch.max_landmark_depth", max_landmark_depth);
  if (max_landmark_depth <= min_landmark_depth) {
    ThrowConfigError("backend.batch.max_landmark_depth",
                     "must exceed backend.batch.min_landmark_depth");
  }
}

void BatchRefinerOptions::Read(ConfigReader* config) {
  config->Get("backend.batch.max_iterations", &max_iterations);
  config->GetChoice("backend.batch.loss", {"huber", "cauchy", "none"}, &loss);
  config->Get("backend.batch.loss_scale", &loss_scale);
  config->Get("backend.batch.use_alignment_residual", &use_alignment_residual);
  config->Get("backend.batch.alignment_weight", &alignment_weight);
  config->Get("backend.batch.alignment_min_disparity_px", &alignment_min_disparity_px);
  config->Get("backend.batch.chi2_threshold", &chi2_threshold);
  config->Get("backend.batch.chi2_threshold_mono", &chi2_threshold_mono);
  config->Get("backend.batch.outlier_rounds", &outlier_rounds);
  config->Get("backend.batch.refine_iterations_after_culling", &refine_iterations_after_culling);
  config->Get("backend.batch.num_threads", &num_threads);
  config->Get("backend.batch.min_landmark_depth", &min_landmark_depth);
  config->Get("backend.batch.max_landmark_depth", &max_landmark_depth);
  Validate();
}

BatchRefiner::BatchRefiner(const BatchRefinerOptions& options) : options_(options) {
  options_.Validate();
}

BatchRefineSummary BatchRefiner::Refine(const StereoCamera& camera, WindowProblem* problem) const {
  BundleSettings s;
  s.max_iterations = options_.max_iterations;
  s.max_solver_time_s = 0.0;
  s.loss = options_.loss;
  s.loss_scale = options_.loss_scale;
  s.use_alignment_residual = options_.use_alignment_residual && options_.alignment_weight > 0.0;
  s.alignment_weight = options_.alignment_weight;
  s.alignment_min_disparity_px = options_.alignment_min_disparity_px;
  s.chi2_stereo = options_.chi2_threshold;
  s.chi2_mono = options_.chi2_threshold_mono;
  s.outlier_rounds = options_.outlier_rounds;
  s.refine_iterations_after_culling = options_.refine_iterations_after_culling;
  s.num_threads = options_.num_threads;
  s.min_landmark_depth = options_.min_landmark_depth;
  s.max_landmark_depth = options_.max_landmark_depth;
  s.fix_first_keyframe = true;
  return SolveBundle(camera, s, problem);
}

}  // namespace stereovo
