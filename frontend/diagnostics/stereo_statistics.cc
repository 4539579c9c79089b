#include "frontend/diagnostics/stereo_statistics.h"

#include <algorithm>
#include <cmath>

#include "core/util/error.h"

namespace stereovo {

namespace {

double MedianOf(std::vector<int> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t mid = v.size() / 2;
  return v.size() % 2 == 1 ? v[mid] : 0.5 * (v[mid - 1] + v[mid]);
}

}  // namespace

StereoStatistics::StereoStatistics(double max_disparity_px) {
  if (!(max_disparity_px > 0.0 && max_disparity_px < 1e5)) {
    throw InputError("stereo statistics: the largest disparity must be within (0, 1e5) px");
  }
  bins_.assign(static_cast<size_t>(std::ceil(max_disparity_px / kBinPx)) + 1, 0);
}

void StereoStatistics::AddFrame(const StereoFeatures& features) {
  std::vector<float> disparities;
  disparities.reserve(features.size());
  for (size_t i = 0; i < features.size(); ++i) {
    if (features.HasDepth(i)) {
      disparities.push_back(features.left.keypoints[i].pt.x - features.u_right[i]);
    }
  }
  AddFrame(static_cast<int>(features.size()), disparities);
}

void StereoStatistics::AddFrame(int features, const std::vector<float>& disparities) {
  features_.push_back(features);
  matched_.push_back(static_cast<int>(disparities.size()));
  const double last = static_cast<double>(bins_.size() - 1);
  for (const float d : disparities) {
    const double bin = std::clamp(std::floor(d / kBinPx), 0.0, last);
    ++bins_[static_cast<size_t>(bin)];
  }
  matches_ += static_cast<int64_t>(disparities.size());
}

double StereoStatistics::MedianFeatures() const { return MedianOf(features_); }

double StereoStatistics::MedianMatches() const { return MedianOf(matched_); }

double StereoStatistics::DisparityPercentile(double percent) const {
  if (matches_ == 0) return 0.0;
  const double target = std::clamp(percent, 0.0, 100.0) / 100.0 * static_cast<double>(matches_);
  double below = 0.0;
  for (size_t b = 0; b < bins_.size(); ++b) {
    const double count = static_cast<double>(bins_[b]);
    if (count > 0.0 && below + count >= target) {
      // Matches spread evenly over the bin.
      return (static_cast<double>(b) + (target - below) / count) * kBinPx;
    }
    below += count;
  }
  return static_cast<double>(bins_.size()) * kBinPx;
}

}  // namespace stereovo
