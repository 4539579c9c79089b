#include "backend/disparity_offset.h"

#include <algorithm>
#include <cmath>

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

double Median(std::vector<double> values) {
  const size_t mid = values.size() / 2;
  std::nth_element(values.begin(), values.begin() + static_cast<long>(mid), values.end());
  const double upper = values[mid];
  if (values.size() % 2 == 1) return upper;
  return 0.5 * (upper + *std::max_element(values.begin(), values.begin() + static_cast<long>(mid)));
}

}  // namespace

DisparityOffsetTracker::DisparityOffsetTracker(const DisparityOffsetOptions& options,
                                               double baseline_m)
    : options_(options), baseline_m_(baseline_m) {}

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
  DisparityOffsetTerm term;
  if (!enabled()) return term;
  term.value = value_;
  term.estimate = Observable(problem);
  term.prior = value_;
  term.prior_sigma_px = options_.prior_sigma_px;
  return term;
}

DisparityOffsetTerm DisparityOffsetTracker::RefinementTerm() const {
  DisparityOffsetTerm term;
  if (!enabled()) return term;
  term.value = value_;
  term.estimate = true;
  term.prior = value_;
  term.prior_sigma_px = options_.prior_sigma_px;
  return term;
}

void DisparityOffsetTracker::Add(const WindowProblem& solved) {
  if (!solved.disparity_offset.estimate || !std::isfinite(solved.disparity_offset.value)) return;
  estimates_.push_back(solved.disparity_offset.value);
  value_ = Median(Recent());
  for (const WindowKeyframe& k : solved.keyframes) {
    const auto it = std::lower_bound(keyframes_seen_.begin(), keyframes_seen_.end(), k.id);
    if (it == keyframes_seen_.end() || *it != k.id) keyframes_seen_.insert(it, k.id);
  }
}

std::vector<double> DisparityOffsetTracker::Recent() const {
  const size_t n = std::min(estimates_.size(), static_cast<size_t>(kRecentWindows));
  return std::vector<double>(estimates_.end() - static_cast<long>(n), estimates_.end());
}

DisparityOffsetEstimate DisparityOffsetTracker::Estimate() const {
  DisparityOffsetEstimate e;
  if (!enabled() || estimates_.empty()) return e;
  e.estimated = true;
  e.px = value_;
  e.windows_used = static_cast<int>(estimates_.size());
  e.frames_used = static_cast<int>(keyframes_seen_.size());
  // Batch means: consecutive window estimates share keyframes, landmarks and whatever error
  // those carry, so their spread understates the uncertainty of their median. The medians of up
  // to kBatches consecutive runs of windows are close to independent; sigma is the standard
  // error of their mean.
  const std::vector<double> recent = Recent();
  const int n = static_cast<int>(recent.size());
  const int batches = std::min(kBatches, n / kMinWindowsPerBatch);
  if (batches < kMinBatches) {
    e.sigma_px = options_.prior_sigma_px;
    return e;
  }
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
  e.sigma_px = std::sqrt(sum2 / (batches - 1) / batches);
  return e;
}

}  // namespace stereovo
