#include "backend/odometry_options.h"

#include <cmath>
#include <string>

#include "core/util/error.h"

namespace stereovo {

void KeyframeOptions::Validate() const {
  if (!(min_tracked_ratio >= 0.0 && min_tracked_ratio <= 1.0)) {
    ThrowOptionError(&min_tracked_ratio, "must be in [0, 1]");
  }
  if (min_tracked < 0 || min_tracked > 10000) {
    ThrowOptionError(&min_tracked, "must be in [0, 10000]");
  }
  if (max_frames_between < 1 || max_frames_between > 1000) {
    ThrowOptionError(&max_frames_between, "must be in [1, 1000]");
  }
  if (!(max_distance_m > 0.0 && max_distance_m <= 1000.0)) {
    ThrowOptionError(&max_distance_m, "must be in (0, 1000]");
  }
  if (!(every_frame_above_offset_px >= 0.0 && every_frame_above_offset_px <= 100.0)) {
    ThrowOptionError(&every_frame_above_offset_px, "must be in [0, 100] (0: off)");
  }
}

void WindowOptions::Validate() const {
  if (size < 2 || size > 50) ThrowOptionError(&size, "must be in [2, 50]");
  if (fixed_keyframes < 1 || fixed_keyframes >= size) {
    ThrowOptionError(&fixed_keyframes, "must be in [1, {other} - 1]", &size);
  }
  if (solve_every < 1 || solve_every >= size) {
    ThrowOptionError(&solve_every, "must be in [1, {other} - 1]", &size);
  }
  if (apply_after_frames < 1 || apply_after_frames > 100) {
    ThrowOptionError(&apply_after_frames, "must be in [1, 100]");
  }
}

void DisparityOffsetOptions::Validate() const {
  if (!(prior_sigma_px > 0.0 && prior_sigma_px <= 100.0)) {
    ThrowOptionError(&prior_sigma_px, "must be in (0, 100]");
  }
  if (!(min_travel_baselines >= 0.0 && min_travel_baselines <= 1000.0)) {
    ThrowOptionError(&min_travel_baselines, "must be in [0, 1000]");
  }
  if (!(time_offset_prior_sigma_ms > 0.0 && time_offset_prior_sigma_ms <= 100.0)) {
    ThrowOptionError(&time_offset_prior_sigma_ms, "must be in (0, 100]");
  }
  if (!(profile_rows >= 0 && profile_rows <= kMaxProfileBands)) {
    ThrowOptionError(&profile_rows, "must be in [0, " + std::to_string(kMaxProfileBands) + "]");
  }
  if (!(profile_columns >= 0 && profile_columns <= kMaxProfileBands)) {
    ThrowOptionError(&profile_columns, "must be in [0, " + std::to_string(kMaxProfileBands) + "]");
  }
  if (!(field_prior_sigma_px > 0.0 && field_prior_sigma_px <= 100.0)) {
    ThrowOptionError(&field_prior_sigma_px, "must be in (0, 100]");
  }
  for (const double* c : {&offset_px, &field_rows_px, &field_columns_px}) {
    if (!(std::abs(*c) <= 100.0)) ThrowOptionError(c, "must be in [-100, 100]");
  }
}

OdometryOptions OdometryOptions::Resolved() const {
  OdometryOptions resolved = *this;
  const bool pnp = mode == OdometryMode::kPnp;
  FeatureOptions& features = resolved.frontend.features;
  if (features.pyramid == PyramidMethod::kAuto) {
    features.pyramid = pnp ? PyramidMethod::kDirect : PyramidMethod::kCascade;
  }
  StereoOptions& stereo = resolved.frontend.stereo;
  if (stereo.subpixel_method == SubpixelMethod::kAuto) {
    stereo.subpixel_method = pnp ? SubpixelMethod::kParabola : SubpixelMethod::kAlign;
  }
  return resolved;
}

void OdometryOptions::Validate() const {
  frontend.Validate();
  keyframes.Validate();
  window.Validate();
  optimizer.Validate();
  batch.Validate();
  disparity_offset.Validate();
  loops.Validate();
  // The loops' refinement pass takes the batch refinement's overlap.
  if (loops.refine_block_keyframes > 0 && loops.refine_block_keyframes <= batch.block_overlap) {
    ThrowOptionError(&loops.refine_block_keyframes, "must be 0 or more than {other}",
                     &batch.block_overlap);
  }
}

}  // namespace stereovo
