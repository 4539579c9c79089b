#include "backend/sliding_window_optimizer.h"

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

void WindowOptimizerOptions::Validate() const {
  if (max_iterations < 1) ThrowConfigError("backend.max_iterations", "must be at least 1");
  if (!std::isfinite(max_solver_time_s)) {
    ThrowConfigError("backend.max_solver_time_s", "must be finite (<= 0 disables the limit)");
  }
  if (!IsKnownLossName(loss)) {
    ThrowConfigError("backend.loss", "must be huber, cauchy or none, got '" + loss + "'");
  }
  RequirePositive("backend.loss_scale", loss_scale);
  if (!(alignment_weight >= 0.0) || !std::isfinite(alignment_weight)) {
    ThrowConfigError("backend.alignment_weight", "must be a non-negative number");
  }
  RequirePositive("backend.alignment_min_disparity_px", alignment_min_disparity_px);
  RequirePositive("backend.chi2_threshold", chi2_threshold);
  RequirePositive("backend.chi2_threshold_mono", chi2_threshold_mono);
  if (outlier_rounds < 0) ThrowConfigError("backend.outlier_rounds", "must be >= 0");
  if (refine_iterations_after_culling < 0) {
    ThrowConfigError("backend.refine_iterations_after_culling", "must be >= 0");
  }
  if (num_threads < 1) ThrowConfigError("backend.num_threads", "must be at least 1");
  RequirePositive("backend.min_landmark_depth", min_landmark_depth);
  RequirePositive("backend.max_landmark_depth", max_landmark_depth);
  if (max_landmark_depth <= min_landmark_depth) {
    ThrowConfigError("backend.max_landmark_depth", "must exceed backend.min_landmark_depth");
  }
}

void WindowOptimizerOptions::Read(ConfigReader* config) {
  config->Get("backend.max_iterations", &max_iterations);
  config->Get("backend.max_solver_time_s", &max_solver_time_s);
  config->GetChoice("backend.loss", {"huber", "cauchy", "none"}, &loss);
  config->Get("backend.loss_scale", &loss_scale);
  config->Get("backend.use_alignment_residual", &use_alignment_residual);
  config->Get("backend.alignment_weight", &alignment_weight);
  config->Get("backend.alignment_min_disparity_px", &alignment_min_disparity_px);
  config->Get("backend.chi2_threshold", &chi2_threshold);
  config->Get("backend.chi2_threshold_mono", &chi2_threshold_mono);
  config->Get("backend.outlier_rounds", &outlier_rounds);
  config->Get("backend.refine_iterations_after_culling", &refine_iterations_after_culling);
  config->Get("backend.num_threads", &num_threads);
  config->Get("backend.min_landmark_depth", &min_landmark_depth);
  config->Get("backend.max_landmark_depth", &max_landmark_depth);
  Validate();
}

WindowSolveSummary Optimize(const StereoCamera& camera, const WindowOptimizerOptions& options,
                            WindowProblem* problem) {
  options.Validate();
  BundleSettings s;
  s.max_iterations = options.max_iterations;
  s.max_solver_time_s = options.max_solver_time_s;
  s.loss = options.loss;
  s.loss_scale = options.loss_scale;
  s.use_alignment_residual = options.use_alignment_residual && options.alignment_weight > 0.0;
  s.alignment_weight = options.alignment_weight;
  s.alignment_min_disparity_px = options.alignment_min_disparity_px;
  s.chi2_stereo = options.chi2_threshold;
  s.chi2_mono = options.chi2_threshold_mono;
  s.outlier_rounds = options.outlier_rounds;
  s.refine_iterations_after_culling = options.refine_iterations_after_culling;
  s.num_threads = options.num_threads;
  s.min_landmark_depth = options.min_landmark_depth;
  s.max_landmark_depth = options.max_landmark_depth;
  s.fix_first_keyframe = false;
  return SolveBundle(camera, s, problem);
}

}  // namespace stereovo
