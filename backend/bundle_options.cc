#include "backend/bundle_options.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace stereovo {
namespace {

void RequirePositive(const double& field) {
  if (!(field > 0.0) || !std::isfinite(field)) {
    ThrowOptionError(&field, "must be a positive number, got " + std::to_string(field));
  }
}

}  // namespace

void BundleOptions::Validate() const {
  if (max_iterations < 1) ThrowOptionError(&max_iterations, "must be at least 1");
  RequirePositive(loss_scale);
  if (!(alignment_weight >= 0.0) || !std::isfinite(alignment_weight)) {
    ThrowOptionError(&alignment_weight, "must be a non-negative number");
  }
  RequirePositive(alignment_min_disparity_px);
  RequirePositive(chi2_threshold);
  RequirePositive(chi2_threshold_mono);
  if (outlier_rounds < 0) ThrowOptionError(&outlier_rounds, "must be >= 0");
  if (refine_iterations_after_culling < 0) {
    ThrowOptionError(&refine_iterations_after_culling, "must be >= 0");
  }
  if (num_threads < 1) ThrowOptionError(&num_threads, "must be at least 1");
  RequirePositive(disparity_sigma_ratio);
  RequirePositive(min_landmark_depth);
  RequirePositive(max_landmark_depth);
  if (max_landmark_depth <= min_landmark_depth) {
    ThrowOptionError(&max_landmark_depth, "must exceed {other}", &min_landmark_depth);
  }
}

}  // namespace stereovo
