#include "frontend/row_alignment.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "frontend/stereo_matcher.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 360;

struct Pair {
  cv::Mat left, right;
};

// A band-limited texture evaluated exactly at x + dx: a sum of plane waves with random
// directions, phases and wavelengths of 3 to 12 px. (An interpolated shift, e.g. warpAffine,
// is not an exact one: cubic interpolation's phase error depends on the fractional shift, by
// as much as the sub-pixel errors measured here.)
cv::Mat Waves(uint64_t seed, double dx) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uniform(0.0, 1.0);
  constexpr int kWaves = 40;
  std::vector<double> wx(kWaves), wy(kWaves), phase(kWaves);
  for (int k = 0; k < kWaves; ++k) {
    const double omega = 2.0 * M_PI / (3.0 + 9.0 * uniform(rng));
    const double angle = 2.0 * M_PI * uniform(rng);
    wx[k] = omega * std::cos(angle);
    wy[k] = omega * std::sin(angle);
    phase[k] = 2.0 * M_PI * uniform(rng);
  }
  // sin(a + b) = sin a cos b + cos a sin b, with a along the row and b down the column.
  cv::Mat sin_a(kWaves, kWidth, CV_64F), cos_a(kWaves, kWidth, CV_64F);
  for (int k = 0; k < kWaves; ++k) {
    for (int x = 0; x < kWidth; ++x) {
      sin_a.at<double>(k, x) = std::sin(wx[k] * (x + dx));
      cos_a.at<double>(k, x) = std::cos(wx[k] * (x + dx));
    }
  }
  cv::Mat image(kHeight, kWidth, CV_8UC1);
  std::vector<double> sin_b(kWaves), cos_b(kWaves);
  for (int y = 0; y < kHeight; ++y) {
    for (int k = 0; k < kWaves; ++k) {
      sin_b[k] = std::sin(wy[k] * y + phase[k]);
      cos_b[k] = std::cos(wy[k] * y + phase[k]);
    }
    for (int x = 0; x < kWidth; ++x) {
      double sum = 0.0;
      for (int k = 0; k < kWaves; ++k) {
        sum += sin_a.at<double>(k, x) * cos_b[k] + cos_a.at<double>(k, x) * sin_b[k];
      }
      image.at<uchar>(y, x) = cv::saturate_cast<uchar>(128.0 + 110.0 * sum / std::sqrt(kWaves));
    }
  }
  return image;
}

// The right image is the left one moved left by `disparity`.
Pair MakePair(double disparity, uint64_t seed) {
  return {Waves(seed, 0.0), Waves(seed, disparity)};
}

// Mean signed disparity error (measured minus true) of the sparse matcher's matches.
double MeanSignedError(const Pair& pair, double disparity, SubpixelMethod method, int* matched) {
  FeatureOptions fo;
  fo.type = FeatureType::kFastOrb;
  fo.max_features = 1000;
  const FeatureExtractor extractor(fo);
  StereoOptions so;
  so.subpixel_method = method;
  const StereoMatcher matcher(test::MakeCamera(kWidth, kHeight), so, true);
  const StereoFeatures sf =
      matcher.Match(pair.left, pair.right, extractor.Extract(pair.left, CameraSide::kLeft),
                    extractor.Extract(pair.right, CameraSide::kRight));
  double sum = 0.0;
  int n = 0;
  for (size_t i = 0; i < sf.size(); ++i) {
    if (!sf.HasDepth(i)) continue;
    const double e = sf.left.keypoints[i].pt.x - sf.u_right[i] - disparity;
    if (std::abs(e) > 1.0) continue;  // a mismatch, not a sub-pixel error
    sum += e;
    ++n;
  }
  *matched = n;
  return n > 0 ? sum / n : 0.0;
}

TEST(AlignAlongRow, RecoversFractionalShiftsFromAnyStartWithinAPixel) {
  const double d = 9.375;
  const Pair pair = MakePair(d, 41);
  std::vector<double> errors;
  for (int v = 40; v < kHeight - 40; v += 23) {
    for (int u = 60; u < kWidth - 60; u += 29) {
      for (const double start_error : {-0.7, -0.3, 0.0, 0.4, 0.8}) {
        float column = static_cast<float>(u - d + start_error);
        if (!AlignAlongRow(pair.left, pair.right, u, v, RowAlignmentOptions(), &column)) {
          ADD_FAILURE() << u << ", " << v << " from " << start_error;
          continue;
        }
        errors.push_back(std::abs(u - column - d));
      }
    }
  }
  std::sort(errors.begin(), errors.end());
  EXPECT_LT(errors[errors.size() / 2], 0.02);
  EXPECT_LT(errors[errors.size() * 9 / 10], 0.05);
}

TEST(AlignAlongRow, RejectsFlatPatchesAndPatchesOffTheImage) {
  const cv::Mat flat(kHeight, kWidth, CV_8UC1, cv::Scalar(128));
  float column = 300.0f;
  EXPECT_FALSE(AlignAlongRow(flat, flat, 310, 100, RowAlignmentOptions(), &column));
  EXPECT_EQ(column, 300.0f);
  const Pair pair = MakePair(5.0, 42);
  column = 1.0f;
  EXPECT_FALSE(AlignAlongRow(pair.left, pair.right, 6, 100, RowAlignmentOptions(), &column));
  column = 300.0f;
  EXPECT_FALSE(AlignAlongRow(pair.left, pair.right, 305, 1, RowAlignmentOptions(), &column));
}

// Pixel locking: the parabola through three SAD costs pulls sub-pixel disparities towards whole
// pixels, so its mean error swings with the fractional part; the row alignment's does not.
TEST(AlignAlongRow, DoesNotLockDisparitiesToWholePixels) {
  double worst_parabola = 0.0, worst_align = 0.0;
  for (int eighths = 1; eighths < 8; ++eighths) {
    const double d = 7.0 + eighths / 8.0;
    const Pair pair = MakePair(d, 50 + eighths);
    int n_parabola = 0, n_align = 0;
    const double parabola = MeanSignedError(pair, d, SubpixelMethod::kParabola, &n_parabola);
    const double align = MeanSignedError(pair, d, SubpixelMethod::kAlign, &n_align);
    ASSERT_GT(n_align, n_parabola * 9 / 10) << "d " << d;
    std::printf("d %.3f: mean error parabola %+.4f px (%d), align %+.4f px (%d)\n", d, parabola,
                n_parabola, align, n_align);
    worst_parabola = std::max(worst_parabola, std::abs(parabola));
    worst_align = std::max(worst_align, std::abs(align));
  }
  EXPECT_LT(worst_align, 0.01);
  EXPECT_LT(worst_align, 0.5 * worst_parabola);
}

}  // namespace
}  // namespace stereovo
