#include "backend/disparity_offset.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>

#include "core/util/median.h"

namespace stereovo {
namespace {

constexpr double kMinDisparityRatio = 2.0;  // p90 / p10 of the window's stereo disparities
constexpr int kMinStereoObservations = 50;
// The estimate is the median of the newest kRecentWindows window estimates: a window solve
// warm-starts from the current estimate and takes a few iterations, so the first windows of a
// run are still on their way from 0 (the 600-frame highway replay with a 1.3 px offset: -1.17 px
// as the median of all 149 windows, -1.19 px of the newest 60).
constexpr int kRecentWindows = 60;
constexpr int kBatches = 10;
constexpr int kMinWindowsPerBatch = 3;
constexpr int kMinBatches = 3;

}  // namespace

DisparityOffsetTracker::DisparityOffsetTracker(const DisparityOffsetOptions& options,
                                               double baseline_m, int width, int height)
    : options_(options),
      baseline_m_(baseline_m),
      width_(width),
      height_(height),
      row_readings_(options.profile_rows),
      column_readings_(options.profile_columns),
      field_rows_value_(options.field_rows_px),
      field_columns_value_(options.field_columns_px),
      value_(options.offset_px) {}

bool DisparityOffsetTracker::Observable(const WindowProblem& problem) const {
  if (problem.keyframes.size() < 2) return false;
  const Eigen::Vector3d first = problem.keyframes.front().T_c_w.inverse().translation();
  double travel = 0.0;
  for (const WindowKeyframe& k : problem.keyframes) {
    travel = std::max(travel, (k.T_c_w.inverse().translation() - first).norm());
  }
  if (travel < options_.min_travel_baselines * baseline_m_) return false;
  std::vector<double> disparities;
  disparities.reserve(problem.observations.size());
  for (const StereoObservation& o : problem.observations) {
    if (!o.outlier && o.IsStereo()) disparities.push_back(o.uvu.x() - o.uvu.z());
  }
  if (static_cast<int>(disparities.size()) < kMinStereoObservations) return false;
  const auto at = [&](double q) {
    auto it = disparities.begin() + static_cast<long>(q * (disparities.size() - 1));
    std::nth_element(disparities.begin(), it, disparities.end());
    return *it;
  };
  const double p10 = at(0.1), p90 = at(0.9);
  return p10 > 0.0 && p90 >= kMinDisparityRatio * p10;
}

DisparityOffsetTerm DisparityOffsetTracker::TermFor(const WindowProblem& problem) const {
  DisparityOffsetTerm term = RefinementTerm();
  term.estimate = term.estimate && Observable(problem);
  term.estimate_time = term.estimate_time && term.estimate;
  term.estimate_field = term.estimate_field && term.estimate;
  term.profile_rows = options_.profile_rows;
  term.profile_columns = options_.profile_columns;
  return term;
}

DisparityOffsetTerm DisparityOffsetTracker::RefinementTerm() const {
  DisparityOffsetTerm term;
  term.field_rows_px = field_rows_value_;
  term.field_columns_px = field_columns_value_;
  term.value = value_;
  if (!enabled()) return term;
  term.estimate_field = field_enabled();
  term.field_prior_rows_px = field_rows_value_;
  term.field_prior_columns_px = field_columns_value_;
  term.field_prior_sigma_px = options_.field_prior_sigma_px;
  term.estimate = true;
  term.prior = value_;
  term.prior_sigma_px = options_.prior_sigma_px;
  term.time_offset_ms = time_value_;
  term.estimate_time = time_enabled();
  term.time_prior_ms = time_value_;
  term.time_prior_sigma_ms = options_.time_offset_prior_sigma_ms;
  return term;
}

void DisparityOffsetTracker::Add(const WindowProblem& solved) {
  const DisparityOffsetTerm& term = solved.disparity_offset;
  if (!term.estimate || !std::isfinite(term.value)) return;
  if (term.estimate_time && !std::isfinite(term.time_offset_ms)) return;
  if (term.estimate_field &&
      !(std::isfinite(term.field_rows_px) && std::isfinite(term.field_columns_px))) {
    return;
  }
  estimates_.push_back(term.value);
  value_ = Median(Recent(estimates_));
  if (term.estimate_time) {
    time_estimates_.push_back(term.time_offset_ms);
    time_value_ = Median(Recent(time_estimates_));
  }
  if (term.estimate_field) {
    field_rows_estimates_.push_back(term.field_rows_px);
    field_columns_estimates_.push_back(term.field_columns_px);
    field_rows_value_ = Median(Recent(field_rows_estimates_));
    field_columns_value_ = Median(Recent(field_columns_estimates_));
  }
  const auto read = [](const std::vector<double>& profile, std::vector<std::vector<double>>* to) {
    if (profile.size() != to->size()) return;
    for (size_t b = 0; b < profile.size(); ++b) {
      if (std::isfinite(profile[b])) (*to)[b].push_back(profile[b]);
    }
  };
  read(term.row_profile, &row_readings_);
  read(term.column_profile, &column_readings_);
  for (const WindowKeyframe& k : solved.keyframes) {
    const auto it = std::lower_bound(keyframes_seen_.begin(), keyframes_seen_.end(), k.id);
    if (it == keyframes_seen_.end() || *it != k.id) keyframes_seen_.insert(it, k.id);
  }
}

std::vector<double> DisparityOffsetTracker::Recent(const std::vector<double>& estimates) {
  const size_t n = std::min(estimates.size(), static_cast<size_t>(kRecentWindows));
  return std::vector<double>(estimates.end() - static_cast<long>(n), estimates.end());
}

DisparityOffsetEstimate DisparityOffsetTracker::Estimate() const {
  DisparityOffsetEstimate e;
  if (!enabled() || estimates_.empty()) return e;
  e.estimated = true;
  e.px = value_;
  e.windows_used = static_cast<int>(estimates_.size());
  e.frames_used = static_cast<int>(keyframes_seen_.size());
  e.sigma_px = BatchMeansSigma(Recent(estimates_), options_.prior_sigma_px);
  if (!time_estimates_.empty()) {
    e.time_estimated = true;
    e.time_offset_ms = time_value_;
    e.time_sigma_ms = BatchMeansSigma(Recent(time_estimates_), options_.time_offset_prior_sigma_ms);
  }
  if (!field_rows_estimates_.empty()) {
    e.field_estimated = true;
    e.field_rows_px = field_rows_value_;
    e.field_columns_px = field_columns_value_;
    e.field_rows_sigma_px =
        BatchMeansSigma(Recent(field_rows_estimates_), options_.field_prior_sigma_px);
    e.field_columns_sigma_px =
        BatchMeansSigma(Recent(field_columns_estimates_), options_.field_prior_sigma_px);
  }
  e.row_profile = Profile(row_readings_, height_);
  e.column_profile = Profile(column_readings_, width_);
  return e;
}

std::vector<OffsetBand> DisparityOffsetTracker::Profile(
    const std::vector<std::vector<double>>& readings, int extent) const {
  std::vector<OffsetBand> profile(readings.size());
  const int bands = static_cast<int>(readings.size());
  for (int b = 0; b < bands; ++b) {
    OffsetBand& band = profile[b];
    // BundleRun's bands: pixel coordinate c is in band floor(c / extent * bands).
    band.begin_px = static_cast<int>(std::ceil(static_cast<double>(b) * extent / bands));
    band.end_px = static_cast<int>(std::ceil(static_cast<double>(b + 1) * extent / bands));
    band.windows = static_cast<int>(readings[b].size());
    if (readings[b].empty()) continue;
    band.estimated = true;
    band.px = Median(Recent(readings[b]));
    band.sigma_px = BatchMeansSigma(Recent(readings[b]), options_.prior_sigma_px);
  }
  return profile;
}

double DisparityOffsetTracker::BatchMeansSigma(const std::vector<double>& recent, double fallback) {
  // Batch means: consecutive window estimates share keyframes, landmarks and whatever error
  // those carry, so their spread understates the uncertainty of their median. The medians of up
  // to kBatches consecutive runs of windows are close to independent; sigma is the standard
  // error of their mean.
  const int n = static_cast<int>(recent.size());
  const int batches = std::min(kBatches, n / kMinWindowsPerBatch);
  if (batches < kMinBatches) return fallback;
  std::vector<double> medians;
  double mean = 0.0;
  for (int b = 0; b < batches; ++b) {
    const auto begin = recent.begin() + static_cast<long>(b) * n / batches;
    const auto end = recent.begin() + static_cast<long>(b + 1) * n / batches;
    medians.push_back(Median(std::vector<double>(begin, end)));
    mean += medians.back() / batches;
  }
  double sum2 = 0.0;
  for (double m : medians) sum2 += (m - mean) * (m - mean);
  return std::sqrt(sum2 / (batches - 1) / batches);
}

}  // namespace stereovo
