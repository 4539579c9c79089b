#pragma once

#include <vector>

#include "backend/odometry_options.h"
#include "backend/window_problem.h"

namespace stereovo {

// One band of the offset's profile over the image (DisparityOffsetOptions::profile_rows and
// profile_columns): the offset the image rows (or columns) [begin_px, end_px) read in the window
// solves, with the poses shared and each band its own offset. Made like the estimate: the median
// of the newest window readings, with a batch-means sigma.
struct OffsetBand {
  int begin_px = 0;
  int end_px = 0;
  bool estimated = false;  // some window had enough observations in the band
  double px = 0.0;
  double sigma_px = 0.0;
  int windows = 0;
};

// The disparity offset the window solves estimated, for reports (measured minus implied
// disparity, px; negative when measured disparities are too small).
struct DisparityOffsetEstimate {
  bool estimated = false;  // estimation was on (ba) and at least one window could observe it
  double px = 0.0;
  double sigma_px = 0.0;  // 1-sigma uncertainty of px (0 when not estimated)
  int windows_used = 0;   // window solves that observed it
  int frames_used = 0;    // distinct keyframes in those windows
  // The left-right exposure time offset, when estimated (ms; positive: right after left).
  bool time_estimated = false;
  double time_offset_ms = 0.0;
  double time_sigma_ms = 0.0;
  // Top band first, and left band first; empty when not measured.
  std::vector<OffsetBand> row_profile, column_profile;
  // The disparity field (DisparityOffsetOptions::estimate_field; px), when estimated.
  bool field_estimated = false;
  double field_rows_px = 0.0, field_columns_px = 0.0;
  double field_rows_sigma_px = 0.0, field_columns_sigma_px = 0.0;
};

// A prior at 0 would pull every window towards 0 by sigma_data^2 / (sigma_data^2 + sigma_prior^2):
// 8 % where far points leave a window little information (the highway replay: -1.19 px for a
// 1.3 px offset); centred on the estimate, the pull vanishes at the fixed point.
//
// Online self-calibration of the right camera's disparity offset (its principal point cx against
// the calibration): every window solve that can observe it estimates it jointly with the poses and
// points, under a prior N(current estimate, prior_sigma_px^2) (offset_px before the first); the
// run's estimate is the median of the newest 60 window estimates (the first windows of a run are
// still converging), and the frontend triangulates with disparities corrected by it.
//
// Observable means motion parallax can tell the offset from a scale: the window's keyframes
// travelled at least min_travel_baselines stereo baselines (standing still, stereo depth alone
// cannot tell an offset from different depths), and its stereo disparities vary (the 90th
// percentile at least twice the 10th: at one depth an offset is a scale of the trajectory).
// Otherwise the window uses the current estimate as a constant.
//
// sigma_px is the standard error by batch means: those window estimates in up to 10 consecutive
// batches (of at least 3 windows), the spread of the batch medians over the square root of their
// number; prior_sigma_px with fewer than 3 batches.
//
// With estimate_time_offset, the same windows also estimate the right camera's exposure time
// offset (DisparityOffsetTerm::time_offset_ms) under a prior centred on its estimate so far, and
// its estimate and sigma are made the same way. It is observable where the image moves
// differently across the window's points: forward motion (outward flow of both signs) and turns.
//
// With estimate_field, the same windows also estimate the disparity field's two coefficients
// (DisparityOffsetTerm::field_rows_px, field_columns_px) under a prior centred on their estimate
// so far (the configured values at first), each made the same way. Without it the configured
// field is applied as a constant.
class DisparityOffsetTracker {
 public:
  // The image size names the profile's bands in pixels (the window solves need it for the bands:
  // StereoCamera::width and height).
  DisparityOffsetTracker(const DisparityOffsetOptions& options, double baseline_m, int width = 0,
                         int height = 0);

  bool enabled() const { return options_.estimate; }
  bool time_enabled() const { return options_.estimate && options_.estimate_time_offset; }
  bool field_enabled() const { return options_.estimate && options_.estimate_field; }
  // The current estimates (the configured offset, or 0 for the time offset, before any window
  // observed them, or when disabled).
  double value() const { return value_; }
  double time_offset_ms() const { return time_value_; }
  // The disparity field's coefficients (the configured ones until estimated).
  double field_rows_px() const { return field_rows_value_; }
  double field_columns_px() const { return field_columns_value_; }
  // The term a window solve over `problem` starts from.
  DisparityOffsetTerm TermFor(const WindowProblem& problem) const;
  // The term of a batch refinement block: the current estimate, refined when enabled.
  DisparityOffsetTerm RefinementTerm() const;
  // Takes the offset a usable solve estimated (when its term had `estimate`).
  void Add(const WindowProblem& solved);
  DisparityOffsetEstimate Estimate() const;

 private:
  bool Observable(const WindowProblem& problem) const;
  // The newest window estimates an estimate is made of.
  static std::vector<double> Recent(const std::vector<double>& estimates);
  // Batch-means standard error of the median of `recent`; `fallback` with too few windows.
  static double BatchMeansSigma(const std::vector<double>& recent, double fallback);
  // The profile from each band's window readings, over an image `extent` px wide (or high).
  std::vector<OffsetBand> Profile(const std::vector<std::vector<double>>& readings,
                                  int extent) const;

  DisparityOffsetOptions options_;
  double baseline_m_;
  int width_, height_;
  std::vector<std::vector<double>> row_readings_, column_readings_;  // per band, per window
  std::vector<double> estimates_;
  std::vector<double> time_estimates_;
  double time_value_ = 0.0;
  std::vector<double> field_rows_estimates_, field_columns_estimates_;
  double field_rows_value_ = 0.0, field_columns_value_ = 0.0;
  std::vector<int> keyframes_seen_;  // sorted ids of the keyframes in observing windows
  double value_ = 0.0;
};

}  // namespace stereovo
