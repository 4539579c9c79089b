#pragma once

#include <cmath>
#include <string>

#include "backend/bundle_adjuster.h"
#include "backend/robust_loss.h"
#include "core/util/error.h"

namespace stereovo {

// The option fields that WindowOptimizerOptions and BatchRefinerOptions share (same names, own
// defaults), validated and turned into BundleSettings in one place. `prefix` is the config
// section, "backend." or "backend.batch.". The keys are read in backend/odometry_config.cc.

inline void RequirePositiveOption(const std::string& key, double value) {
  if (!(value > 0.0) || !std::isfinite(value)) {
    ThrowConfigError(key, "must be a positive number, got " + std::to_string(value));
  }
}

template <typename Options>
void ValidateBundleOptions(const Options& o, const std::string& prefix) {
  if (o.max_iterations < 1) ThrowConfigError(prefix + "max_iterations", "must be at least 1");
  RequirePositiveOption(prefix + "loss_scale", o.loss_scale);
  if (!(o.alignment_weight >= 0.0) || !std::isfinite(o.alignment_weight)) {
    ThrowConfigError(prefix + "alignment_weight", "must be a non-negative number");
  }
  RequirePositiveOption(prefix + "alignment_min_disparity_px", o.alignment_min_disparity_px);
  RequirePositiveOption(prefix + "chi2_threshold", o.chi2_threshold);
  RequirePositiveOption(prefix + "chi2_threshold_mono", o.chi2_threshold_mono);
  if (o.outlier_rounds < 0) ThrowConfigError(prefix + "outlier_rounds", "must be >= 0");
  if (o.refine_iterations_after_culling < 0) {
    ThrowConfigError(prefix + "refine_iterations_after_culling", "must be >= 0");
  }
  if (o.num_threads < 1) ThrowConfigError(prefix + "num_threads", "must be at least 1");
  RequirePositiveOption(prefix + "disparity_sigma_ratio", o.disparity_sigma_ratio);
  RequirePositiveOption(prefix + "min_landmark_depth", o.min_landmark_depth);
  RequirePositiveOption(prefix + "max_landmark_depth", o.max_landmark_depth);
  if (o.max_landmark_depth <= o.min_landmark_depth) {
    ThrowConfigError(prefix + "max_landmark_depth", "must exceed " + prefix + "min_landmark_depth");
  }
}

template <typename Options>
BundleSettings ToBundleSettings(const Options& o) {
  BundleSettings s;
  s.max_iterations = o.max_iterations;
  s.loss = o.loss;
  s.loss_scale = o.loss_scale;
  s.use_alignment_residual = o.use_alignment_residual && o.alignment_weight > 0.0;
  s.alignment_weight = o.alignment_weight;
  s.alignment_min_disparity_px = o.alignment_min_disparity_px;
  s.chi2_stereo = o.chi2_threshold;
  s.chi2_mono = o.chi2_threshold_mono;
  s.outlier_rounds = o.outlier_rounds;
  s.refine_iterations_after_culling = o.refine_iterations_after_culling;
  s.num_threads = o.num_threads;
  s.min_landmark_depth = o.min_landmark_depth;
  s.max_landmark_depth = o.max_landmark_depth;
  s.stereo_residual = o.stereo_residual;
  s.disparity_sigma_ratio = o.disparity_sigma_ratio;
  return s;
}

}  // namespace stereovo
