#include "backend/loop_options.h"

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

void RequireNonNegative(const double& field) {
  if (!(field >= 0.0) || !std::isfinite(field)) {
    ThrowOptionError(&field, "must be a non-negative number, got " + std::to_string(field));
  }
}

void RequireRange(const int& field, int low, int high) {
  if (field < low || field > high) {
    ThrowOptionError(&field, "must be in [" + std::to_string(low) + ", " + std::to_string(high) +
                                 "], got " + std::to_string(field));
  }
}

}  // namespace

void LoopOptions::Validate() const {
  RequirePositive(min_path_m);
  RequirePositive(min_radius_m);
  RequireNonNegative(drift_percent);
  RequirePositive(max_radius_m);
  if (max_radius_m < min_radius_m) {
    ThrowOptionError(&max_radius_m, "must be at least {other}", &min_radius_m);
  }
  if (!(max_view_angle_deg > 0.0 && max_view_angle_deg <= 90.0)) {
    ThrowOptionError(&max_view_angle_deg, "must be in (0, 90] degrees");
  }
  RequireRange(candidates_per_keyframe, 1, 50);
  RequireRange(max_features, 20, 100000);
  if (!(matcher.ratio > 0.0 && matcher.ratio <= 1.0)) {
    ThrowOptionError(&matcher.ratio, "must be in (0, 1]");
  }
  RequireRange(ransac.max_iterations, 1, 100000);
  if (!(ransac.reprojection_threshold_px > 0.0 && ransac.reprojection_threshold_px <= 50.0)) {
    ThrowOptionError(&ransac.reprojection_threshold_px, "must be in (0, 50]");
  }
  RequireRange(min_inliers, 6, 100000);
  if (!(min_inlier_ratio > 0.0 && min_inlier_ratio <= 1.0)) {
    ThrowOptionError(&min_inlier_ratio, "must be in (0, 1]");
  }
  RequirePositive(max_rotation_drift_deg);
  RequireNonNegative(rotation_drift_deg_per_100m);
  RequireRange(neighbour_keyframes, 1, 100);
  RequirePositive(agreement_m);
  RequirePositive(agreement_deg);
  RequirePositive(odometry_sigma_m);
  RequireNonNegative(odometry_sigma_ratio);
  RequirePositive(odometry_sigma_deg);
  RequirePositive(loop_sigma_m);
  RequirePositive(loop_sigma_deg);
  RequirePositive(loop_loss_scale);
  RequireRange(pose_graph_iterations, 1, 10000);
  RequireRange(refine_block_keyframes, 0, 100000);
}

}  // namespace stereovo
