#include "frontend/diagnostics/stereo_statistics.h"

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

TEST(StereoStatistics, EmptyRunGivesZeros) {
  const StereoStatistics s;
  EXPECT_EQ(s.frames(), 0);
  EXPECT_EQ(s.matches(), 0);
  EXPECT_EQ(s.MedianFeatures(), 0.0);
  EXPECT_EQ(s.MedianMatches(), 0.0);
  EXPECT_EQ(s.DisparityPercentile(50), 0.0);
}

TEST(StereoStatistics, MediansOfTheFrameCounts) {
  StereoStatistics s;
  s.AddFrame(100, {1.0f, 2.0f});
  s.AddFrame(300, {1.0f, 2.0f, 3.0f, 4.0f});
  s.AddFrame(200, {});
  EXPECT_EQ(s.frames(), 3);
  EXPECT_EQ(s.matches(), 6);
  EXPECT_DOUBLE_EQ(s.MedianFeatures(), 200.0);
  EXPECT_DOUBLE_EQ(s.MedianMatches(), 2.0);
  s.AddFrame(400, {5.0f});
  EXPECT_DOUBLE_EQ(s.MedianFeatures(), 250.0);  // even count: the mean of the middle two
  EXPECT_DOUBLE_EQ(s.MedianMatches(), 1.5);
}

TEST(StereoStatistics, PercentilesOfEvenlySpreadDisparities) {
  // 4000 disparities spread evenly over [0, 100) px: the p-th percentile is p px, to the bin.
  StereoStatistics s(160.0);
  std::vector<float> d;
  for (int i = 0; i < 4000; ++i) d.push_back(0.025f * static_cast<float>(i) + 0.0125f);
  s.AddFrame(4000, d);
  for (const double p : {10.0, 25.0, 50.0, 75.0, 90.0}) {
    EXPECT_NEAR(s.DisparityPercentile(p), p, StereoStatistics::kBinPx) << p;
  }
  EXPECT_LE(s.DisparityPercentile(10), s.DisparityPercentile(25));
}

TEST(StereoStatistics, PercentileWithinASingleBinAndClampedAtTheTop) {
  StereoStatistics s(8.0);
  s.AddFrame(3, {3.1f, 3.1f, 3.1f, 3.1f});  // all in bin [3.0, 3.25)
  EXPECT_NEAR(s.DisparityPercentile(50), 3.125, 1e-12);
  EXPECT_GE(s.DisparityPercentile(0), 3.0);
  EXPECT_LE(s.DisparityPercentile(100), 3.25);
  StereoStatistics top(8.0);
  top.AddFrame(2, {500.0f, -1.0f});  // beyond the largest disparity, and below 0
  EXPECT_LE(top.DisparityPercentile(100), 8.25);
  EXPECT_GE(top.DisparityPercentile(0), 0.0);
}

TEST(StereoStatistics, FromStereoFeaturesCountsOnlyTheMatched) {
  StereoFeatures f;
  for (int i = 0; i < 5; ++i) f.left.keypoints.emplace_back(100.0f + i, 50.0f, 7.0f);
  f.u_right = {90.0f, -1.0f, 96.0f, -1.0f, -1.0f};  // disparities 10 and 6
  f.points.resize(5);
  f.trusted.assign(5, true);
  StereoStatistics s;
  s.AddFrame(f);
  EXPECT_EQ(s.matches(), 2);
  EXPECT_DOUBLE_EQ(s.MedianFeatures(), 5.0);
  EXPECT_DOUBLE_EQ(s.MedianMatches(), 2.0);
  EXPECT_NEAR(s.DisparityPercentile(25), 6.125, 1e-12);
  EXPECT_NEAR(s.DisparityPercentile(75), 10.125, 1e-12);
}

TEST(StereoStatistics, RejectsABadLargestDisparity) {
  EXPECT_THROW(StereoStatistics(0.0), InputError);
  EXPECT_THROW(StereoStatistics(-3.0), InputError);
}

}  // namespace
}  // namespace stereovo
