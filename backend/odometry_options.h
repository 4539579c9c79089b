#pragma once

#include <array>
#include <cstdint>

#include "backend/batch_refiner.h"
#include "backend/loop_options.h"
#include "backend/sliding_window_optimizer.h"
#include "core/util/enum_names.h"
#include "frontend/frontend.h"

namespace stereovo {

// pnp: the frontend only | ba: with the sliding-window bundle adjustment.
enum class OdometryMode { kPnp, kBa };
constexpr std::array<EnumName<OdometryMode>, 2> EnumNames(OdometryMode) {
  return {{{OdometryMode::kPnp, "pnp"}, {OdometryMode::kBa, "ba"}}};
}

// When a tracked frame becomes a keyframe (its stereo points then extend the map).
struct KeyframeOptions {
  double min_tracked_ratio = 0.5;  // of the inliers the current reference had when created
  int min_tracked = 100;           // absolute floor of tracked inliers
  // 1: every tracked frame; configs/far_field.yaml takes every second one, the better choice on
  // highways and long drives (docs/measurements.md, "Keyframes by the calibration").
  int max_frames_between = 1;
  double max_distance_m = 5.0;  // distance travelled since the reference keyframe
  // While the estimated disparity offset exceeds this many px in magnitude, every tracked frame
  // is a keyframe whatever max_frames_between says, so that the window solves re-estimate it
  // over more keyframes (docs/measurements.md, "Keyframes by the calibration"). 0: off.
  double every_frame_above_offset_px = 0.3;

  void Validate() const;
};

// The sliding window of the `ba` mode.
struct WindowOptions {
  // Keyframes optimized together, and a window solve after every n-th keyframe (and after
  // tracking loss): each keyframe takes part in size / solve_every solves (docs/measurements.md,
  // "Window size and solve interval").
  int size = 8;
  int fixed_keyframes = 1;  // the oldest ones held constant (the gauge)
  int solve_every = 4;
  // A solve runs on a second thread while the next frames are tracked; its result is applied
  // before tracking the frame this many frames after the keyframe that started it (or when the
  // next solve starts, if sooner). Deterministic for any value. 1, before the very next frame, is
  // the most accurate; a longer lag overlaps more tracking (docs/measurements.md, "Window solve
  // lag").
  int apply_after_frames = 1;

  void Validate() const;
};

// ba: the right camera's disparity offset, estimated where motion makes it observable
// (backend/disparity_offset.h). The offset is the measured disparity minus the one the geometry
// implies (negative: measured disparities are too small, e.g. a right principal point stated
// too small by that many pixels).
struct DisparityOffsetOptions {
  static constexpr int kMaxProfileBands = 32;
  bool estimate = true;  // backend.estimate_disparity_offset
  // backend.disparity_offset_px: the offset at the start, applied in every mode: the constant
  // offset when not estimated, the first windows' prior centre when estimated (calib-check
  // --write-config sets it to what it measured).
  double offset_px = 0.0;
  // backend.disparity_offset_prior_sigma_px: of each window's prior, centred on the estimate so
  // far (offset_px at first)
  double prior_sigma_px = 2.0;
  // A window solve adds to the estimate only when its keyframes span at least this many stereo
  // baselines of travel (backend.disparity_offset_min_travel_baselines).
  double min_travel_baselines = 4.0;
  // backend.estimate_time_offset: also estimate the right camera's exposure time offset against
  // the left (DisparityOffsetTerm::time_offset_ms), under a prior of
  // backend.time_offset_prior_sigma_ms centred on the estimate so far.
  bool estimate_time_offset = false;
  double time_offset_prior_sigma_ms = 2.0;
  // How the offset varies over the image, measured in every window that estimates it
  // (DisparityOffsetTerm::profile_rows / profile_columns) and reported (DisparityOffsetEstimate):
  // this many bands of rows (backend.disparity_offset_profile_rows) and of columns
  // (backend.disparity_offset_profile_columns); 0 (the default) measures none. It does not change
  // the trajectory. calib-check measures 8 and 8 unless either is set.
  int profile_rows = 0;
  int profile_columns = 0;
  // A static disparity field over the image on top of the offset (DisparityOffsetTerm's
  // field_rows_px and field_columns_px; core/geometry/disparity_field.h): its coefficients at
  // the start (backend.disparity_field_rows_px, backend.disparity_field_columns_px, px), applied
  // in every mode, and with backend.estimate_disparity_field (ba, with the offset estimated)
  // refined by the windows that estimate the offset, under a prior of
  // backend.disparity_field_prior_sigma_px centred on the estimate so far. On by default: in ba
  // every real clip gains or holds, with --refine 06 loses a little (docs/measurements.md, "The
  // disparity field estimated by default");
  // the prior is tight because the field is static: a window moves it by about what the matching
  // resolves (0.2 px), so one window's errors do not become the field.
  bool estimate_field = true;
  double field_prior_sigma_px = 0.2;
  double field_rows_px = 0.0;
  double field_columns_px = 0.0;

  void Validate() const;
};

// Everything the odometry reads from a configuration file (backend/odometry_config.h binds each
// field to its key). The defaults are those of the option structs: deterministic (no solver time
// budget), the disparity offset estimated, no 3D alignment residual.
struct OdometryOptions {
  OdometryMode mode = OdometryMode::kBa;
  uint64_t seed = 1;
  // ba: batch bundle adjustment over all keyframes, in blocks (backend/block_refinement.h)
  bool refine = false;
  FrontendOptions frontend;
  KeyframeOptions keyframes;
  WindowOptions window;
  WindowOptimizerOptions optimizer;
  BatchRefinerOptions batch;
  DisparityOffsetOptions disparity_offset;
  LoopOptions loops;  // used in ba with refine only

  // Throws OptionError naming the first bad field; ValidateOdometryOptions()
  // (backend/odometry_config.h) reports it by its key.
  void Validate() const;
  // These options with every `auto` choice made for `mode`, the best of each on the real clips:
  // features.pyramid direct in pnp, cascade in ba; stereo.subpixel_method parabola in pnp, align
  // in ba (docs/measurements.md, "Real clips decide the pnp defaults").
  OdometryOptions Resolved() const;
};

}  // namespace stereovo
