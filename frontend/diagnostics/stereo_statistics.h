#pragma once

#include <cstdint>
#include <vector>

#include "frontend/stereo_matcher.h"

namespace stereovo {

// What a run's stereo matching found: per frame the left features and the stereo matches, and
// the disparities (u_left - u_right) of all matches in a histogram of fixed bins, so that a
// run of any length costs the same memory. Frames are added in frame order, which makes the
// summary deterministic.
class StereoStatistics {
 public:
  static constexpr double kBinPx = 0.25;
  // Disparities above max_disparity_px count in the last bin.
  explicit StereoStatistics(double max_disparity_px = 160.0);

  void AddFrame(const StereoFeatures& features);
  // The same from the counts and disparities of a frame (tests).
  void AddFrame(int features, const std::vector<float>& disparities);

  int frames() const { return static_cast<int>(features_.size()); }
  int64_t matches() const { return matches_; }
  // Median over the frames of the per-frame counts (0 without frames).
  double MedianFeatures() const;
  double MedianMatches() const;
  // The disparity below which `percent` of all matches lie, interpolated within its bin
  // (0 without matches).
  double DisparityPercentile(double percent) const;

 private:
  std::vector<int> features_, matched_;  // per frame
  std::vector<int64_t> bins_;
  int64_t matches_ = 0;
};

}  // namespace stereovo
