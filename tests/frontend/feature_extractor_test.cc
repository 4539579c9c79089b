#include "frontend/feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <set>
#include <string>
#include <utility>

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

std::vector<cv::KeyPoint> RandomKeypoints(int n, cv::Size size, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> ux(0.0f, static_cast<float>(size.width - 1));
  std::uniform_real_distribution<float> uy(0.0f, static_cast<float>(size.height - 1));
  std::uniform_real_distribution<float> resp(0.0f, 100.0f);
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < n; ++i)
    kps.emplace_back(cv::Point2f(ux(rng), uy(rng)), 7.0f, -1.0f, resp(rng));
  return kps;
}

int CellOf(const cv::KeyPoint& kp, cv::Size size, int cols, int rows) {
  const int cx = std::clamp(static_cast<int>(kp.pt.x * cols / size.width), 0, cols - 1);
  const int cy = std::clamp(static_cast<int>(kp.pt.y * rows / size.height), 0, rows - 1);
  return cy * cols + cx;
}

bool SameKeypoints(const std::vector<cv::KeyPoint>& a, const std::vector<cv::KeyPoint>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i].pt != b[i].pt || a[i].response != b[i].response || a[i].octave != b[i].octave) {
      return false;
    }
  }
  return true;
}

TEST(BucketKeypoints, KeepsAllWhenUnderQuota) {
  const cv::Size size(640, 360);
  const auto kps = RandomKeypoints(50, size, 1);
  const auto out = BucketKeypoints(kps, size, 8, 4, 100);
  EXPECT_TRUE(SameKeypoints(kps, out));
}

TEST(BucketKeypoints, KeepsAtMostMaxAndSpreadsOverCells) {
  const cv::Size size(640, 360);
  auto kps = RandomKeypoints(3000, size, 2);
  // A cluster of very strong keypoints in one corner must not take the whole quota.
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<float> u(0.0f, 30.0f);
  for (int i = 0; i < 2000; ++i)
    kps.emplace_back(cv::Point2f(u(rng), u(rng)), 7.0f, -1.0f, 1000.0f + u(rng));
  const int cols = 8, rows = 4, max_kp = 320;  // quota 10 per cell
  const auto out = BucketKeypoints(kps, size, cols, rows, max_kp);
  EXPECT_EQ(static_cast<int>(out.size()), max_kp);  // enough candidates: the quota is filled
  std::vector<int> per_cell(cols * rows, 0);
  for (const auto& kp : out) ++per_cell[CellOf(kp, size, cols, rows)];
  for (int c = 0; c < cols * rows; ++c) EXPECT_GE(per_cell[c], 10) << "cell " << c;
  // The corner cell does not hold more than its share plus the redistributed remainder.
  EXPECT_LT(per_cell[0], max_kp / 2);
  // Output keypoints are a subset of the input.
  for (const auto& kp : out) {
    EXPECT_TRUE(std::any_of(kps.begin(), kps.end(), [&](const cv::KeyPoint& k) {
      return k.pt == kp.pt && k.response == kp.response;
    }));
  }
}

TEST(BucketKeypoints, EveryNonEmptyCellKeepsOneAndStrongestWin) {
  const cv::Size size(400, 200);
  const int cols = 4, rows = 2;  // 8 cells of 100 x 100
  std::vector<cv::KeyPoint> kps;
  // Cell 0: 40 weak keypoints; cells 1..7: 5 strong keypoints each except cell 5 (empty).
  for (int i = 0; i < 40; ++i)
    kps.emplace_back(cv::Point2f(10.0f + i, 50.0f), 7.0f, -1.0f, 1.0f + 0.01f * i);
  for (int c = 1; c < 8; ++c) {
    if (c == 5) continue;
    const float x0 = 100.0f * (c % cols), y0 = 100.0f * (c / cols);
    for (int i = 0; i < 5; ++i) {
      kps.emplace_back(cv::Point2f(x0 + 10.0f + 15.0f * i, y0 + 50.0f), 7.0f, -1.0f, 50.0f + i);
    }
  }
  const auto out = BucketKeypoints(kps, size, cols, rows, 16);  // quota 2 per cell
  ASSERT_EQ(out.size(), 16u);
  std::vector<int> per_cell(cols * rows, 0);
  for (const auto& kp : out) ++per_cell[CellOf(kp, size, cols, rows)];
  for (int c = 0; c < 8; ++c) {
    if (c == 5) {
      EXPECT_EQ(per_cell[c], 0);
    } else {
      EXPECT_GE(per_cell[c], 1) << "cell " << c;
    }
  }
  // 6 strong cells x 2 + 2 from the weak cell = 14; the 2 left over go to the strongest of the
  // rest, which are strong-cell keypoints (response 52) rather than weak ones.
  EXPECT_EQ(per_cell[0], 2);
  // Cell 0 keeps its two strongest (the last two added).
  std::vector<float> cell0;
  for (const auto& kp : out) {
    if (CellOf(kp, size, cols, rows) == 0) cell0.push_back(kp.response);
  }
  ASSERT_EQ(cell0.size(), 2u);
  EXPECT_NEAR(std::min(cell0[0], cell0[1]), 1.38f, 1e-5);
  EXPECT_NEAR(std::max(cell0[0], cell0[1]), 1.39f, 1e-5);
}

TEST(BucketKeypoints, Deterministic) {
  const cv::Size size(640, 360);
  auto kps = RandomKeypoints(2000, size, 4);
  // Ties in response are broken by index, not by memory order.
  for (size_t i = 0; i < kps.size(); i += 3) kps[i].response = 42.0f;
  const auto a = BucketKeypoints(kps, size, 16, 6, 500);
  const auto b = BucketKeypoints(kps, size, 16, 6, 500);
  EXPECT_EQ(a.size(), 500u);
  EXPECT_TRUE(SameKeypoints(a, b));
}

class FeatureExtractorTypes : public ::testing::TestWithParam<FeatureType> {};

TEST_P(FeatureExtractorTypes, RespectsLimitsTypesAndMask) {
  const cv::Mat image = test::MakeTexture(cv::Size(640, 360), 11);
  FeatureOptions o;
  o.type = GetParam();
  o.max_features = 500;
  const FeatureExtractor extractor(o);
  for (const CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
    const FeatureSet f = extractor.Extract(image, side);
    SCOPED_TRACE(side == CameraSide::kLeft ? "left" : "right");
    EXPECT_GT(f.size(), 200u);  // textured image: a good fraction of the quota
    EXPECT_LE(static_cast<int>(f.size()), o.max_features);
    EXPECT_EQ(f.descriptors.rows, static_cast<int>(f.size()));
    if (o.type == FeatureType::kSift) {
      EXPECT_EQ(f.descriptors.type(), CV_32F);
      EXPECT_EQ(f.descriptors.cols, 128);
    } else {
      EXPECT_EQ(f.descriptors.type(), CV_8U);
      EXPECT_EQ(f.descriptors.cols, 32);
    }
    const float left_limit = static_cast<float>(o.border_px + o.overlap_margin_px);
    const float right_limit = static_cast<float>(image.cols - o.border_px - o.overlap_margin_px);
    int at_the_border = 0;
    for (const cv::KeyPoint& kp : f.keypoints) {
      if (side == CameraSide::kLeft) {
        EXPECT_GE(kp.pt.x, left_limit);
        EXPECT_LE(kp.pt.x, image.cols - o.border_px);
      } else {
        EXPECT_LE(kp.pt.x, right_limit);
        EXPECT_GE(kp.pt.x, o.border_px);
      }
      EXPECT_GE(kp.pt.y, o.border_px - 1.0f);
      EXPECT_LE(kp.pt.y, image.rows - o.border_px + 1.0f);
      EXPECT_GE(kp.octave, 0);
      EXPECT_LT(kp.octave, o.levels);
      if (kp.pt.x < left_limit + 20.0f) ++at_the_border;
    }
    // The strip next to the mask is used (on the left image it starts at left_limit).
    if (side == CameraSide::kLeft) {
      EXPECT_GT(at_the_border, 0);
    }
  }
}

// features.row_begin / row_end: keypoints only in those rows, in both images.
TEST_P(FeatureExtractorTypes, KeepsToTheRowsAsked) {
  const cv::Mat image = test::MakeTexture(cv::Size(640, 360), 13);
  FeatureOptions o;
  o.type = GetParam();
  o.max_features = 500;
  for (const auto& [begin, end] : {std::pair<int, int>{0, 180}, std::pair<int, int>{180, 0}}) {
    o.row_begin = begin;
    o.row_end = end;
    const FeatureExtractor extractor(o);
    for (const CameraSide side : {CameraSide::kLeft, CameraSide::kRight}) {
      const FeatureSet f = extractor.Extract(image, side);
      EXPECT_GT(f.size(), 200u);
      for (const cv::KeyPoint& kp : f.keypoints) {
        EXPECT_GE(kp.pt.y, begin - 1.0f);
        EXPECT_LE(kp.pt.y, (end > 0 ? end : image.rows) + 1.0f);
      }
    }
  }
}

TEST_P(FeatureExtractorTypes, Deterministic) {
  const cv::Mat image = test::MakeTexture(cv::Size(480, 240), 12);
  FeatureOptions o;
  o.type = GetParam();
  o.max_features = 300;
  const FeatureSet a = FeatureExtractor(o).Extract(image, CameraSide::kLeft);
  const FeatureSet b = FeatureExtractor(o).Extract(image, CameraSide::kLeft);
  ASSERT_GT(a.size(), 0u);
  EXPECT_TRUE(SameKeypoints(a.keypoints, b.keypoints));
  EXPECT_EQ(cv::norm(a.descriptors, b.descriptors, cv::NORM_INF), 0.0);
}

INSTANTIATE_TEST_SUITE_P(AllTypes, FeatureExtractorTypes,
                         ::testing::Values(FeatureType::kOrb, FeatureType::kFastOrb,
                                           FeatureType::kSift));

TEST(FeatureExtractor, FastOrbPyramidKeypointsStayOutOfTheMask) {
  // Every candidate kept (no bucketing loss, low thresholds): keypoints found on coarse pyramid
  // levels are scaled back to full resolution and must still lie inside the unmasked ROI.
  FeatureOptions o;
  o.type = FeatureType::kFastOrb;
  o.max_features = 20000;
  o.fast_threshold = 5;
  o.min_fast_threshold = 1;
  const FeatureExtractor extractor(o);
  const float left_limit = static_cast<float>(o.border_px + o.overlap_margin_px);
  for (uint64_t seed = 0; seed < 3; ++seed) {
    const cv::Mat image = test::MakeTexture(cv::Size(640, 360), 900 + seed);
    const float right_limit = static_cast<float>(image.cols - o.border_px - o.overlap_margin_px);
    const FeatureSet left = extractor.Extract(image, CameraSide::kLeft);
    const FeatureSet right = extractor.Extract(image, CameraSide::kRight);
    ASSERT_GT(left.size(), 2000u);
    int left_in_strip = 0, right_in_strip = 0, outside_rows = 0;
    std::set<int> octaves;
    for (const cv::KeyPoint& kp : left.keypoints) {
      left_in_strip += kp.pt.x < left_limit;
      outside_rows += kp.pt.y < o.border_px || kp.pt.y >= image.rows - o.border_px;
      octaves.insert(kp.octave);
    }
    for (const cv::KeyPoint& kp : right.keypoints) {
      right_in_strip += kp.pt.x >= right_limit;
      outside_rows += kp.pt.y < o.border_px || kp.pt.y >= image.rows - o.border_px;
    }
    EXPECT_EQ(left_in_strip, 0) << "seed " << seed;
    EXPECT_EQ(right_in_strip, 0) << "seed " << seed;
    EXPECT_EQ(outside_rows, 0) << "seed " << seed;
    EXPECT_GE(octaves.size(), 6u);  // the coarse levels are exercised
  }
}

TEST(FeatureExtractor, SiftOctavesAreNormalized) {
  const cv::Mat image = test::MakeTexture(cv::Size(640, 360), 13, 2.5);
  FeatureOptions o;
  o.type = FeatureType::kSift;
  o.max_features = 800;
  const FeatureSet f = FeatureExtractor(o).Extract(image, CameraSide::kLeft);
  ASSERT_GT(f.size(), 100u);
  std::set<int> octaves;
  for (const cv::KeyPoint& kp : f.keypoints) {
    EXPECT_GE(kp.octave, 0);
    EXPECT_LT(kp.octave, o.levels);
    octaves.insert(kp.octave);
  }
  // Raw SIFT octaves pack layer and scale into the upper bits (values like 0x00ff01ff); the
  // normalized ones are small and a textured image yields more than one octave.
  EXPECT_GE(octaves.size(), 2u);
  EXPECT_LE(*octaves.rbegin(), 6);
}

TEST(FeatureExtractor, FastOrbUsesPyramidLevels) {
  const cv::Mat image = test::MakeTexture(cv::Size(640, 360), 14);
  FeatureOptions o;
  o.type = FeatureType::kFastOrb;
  o.max_features = 1000;
  const FeatureSet f = FeatureExtractor(o).Extract(image, CameraSide::kLeft);
  std::set<int> octaves;
  for (const cv::KeyPoint& kp : f.keypoints) octaves.insert(kp.octave);
  EXPECT_GE(octaves.size(), 3u);
  EXPECT_EQ(*octaves.begin(), 0);
}

TEST(LevelToImage, MatchesWhereCvResizeSamples) {
  // cv::resize interpolates a ramp exactly, so each level pixel holds the full-resolution
  // coordinate it was sampled at. KITTI's image size, whose rounded level sizes make the
  // nominal 1.2^level ratio wrong by up to 1.2 px at the far edge.
  const cv::Size image(1226, 370);
  cv::Mat ramp_x(image, CV_32F), ramp_y(image, CV_32F);
  for (int y = 0; y < image.height; ++y) {
    for (int x = 0; x < image.width; ++x) {
      ramp_x.at<float>(y, x) = static_cast<float>(x);
      ramp_y.at<float>(y, x) = static_cast<float>(y);
    }
  }
  double scale = 1.0;
  double worst_nominal = 0.0;
  for (int level = 1; level < 8; ++level) {
    scale *= 1.2;
    const cv::Size size(cvRound(image.width / scale), cvRound(image.height / scale));
    cv::Mat lx, ly;
    cv::resize(ramp_x, lx, size, 0, 0, cv::INTER_LINEAR);
    cv::resize(ramp_y, ly, size, 0, 0, cv::INTER_LINEAR);
    for (int y = 0; y < size.height; y += 7) {
      for (int x = 0; x < size.width; x += 5) {
        const cv::Point2f p =
            LevelToImage(static_cast<float>(x), static_cast<float>(y), size, image);
        ASSERT_NEAR(p.x, lx.at<float>(y, x), 2e-3) << "level " << level << " x " << x;
        ASSERT_NEAR(p.y, ly.at<float>(y, x), 2e-3) << "level " << level << " y " << y;
        worst_nominal =
            std::max(worst_nominal, std::abs((x + 0.5) * scale - 0.5 - lx.at<float>(y, x)));
      }
    }
  }
  EXPECT_GT(worst_nominal, 1.0);  // what the nominal ratio would have got wrong
}

TEST(FeatureExtractor, TinyImageGivesNoFeatures) {
  FeatureOptions o;  // border 16 + margin 32 leave less than 32 columns
  const cv::Mat image = test::MakeTexture(cv::Size(90, 200), 15);
  const FeatureSet f = FeatureExtractor(o).Extract(image, CameraSide::kLeft);
  EXPECT_EQ(f.size(), 0u);
}

// Validate() names the bad field (the key bound to it is checked in odometry_config_test.cc).
template <typename T>
void ExpectRejected(const FeatureOptions& o, T FeatureOptions::*field) {
  try {
    o.Validate();
    ADD_FAILURE() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &(o.*field)) << e.what();
  }
}

TEST(FeatureOptions, ValidateNamesTheField) {
  EXPECT_NO_THROW(FeatureOptions().Validate());
  FeatureOptions o;
  o.max_features = 10;
  ExpectRejected(o, &FeatureOptions::max_features);
  o = FeatureOptions();
  o.scale_factor = 1.0;
  ExpectRejected(o, &FeatureOptions::scale_factor);
  o = FeatureOptions();
  o.levels = 0;
  ExpectRejected(o, &FeatureOptions::levels);
  o = FeatureOptions();
  o.fast_threshold = 0;
  ExpectRejected(o, &FeatureOptions::fast_threshold);
  o = FeatureOptions();
  o.min_fast_threshold = o.fast_threshold + 1;
  ExpectRejected(o, &FeatureOptions::min_fast_threshold);
  o = FeatureOptions();
  o.grid_cols = 0;
  ExpectRejected(o, &FeatureOptions::grid_cols);
  o = FeatureOptions();
  o.grid_rows = 101;
  ExpectRejected(o, &FeatureOptions::grid_rows);
  o = FeatureOptions();
  o.border_px = -1;
  ExpectRejected(o, &FeatureOptions::border_px);
  o = FeatureOptions();
  o.overlap_margin_px = 1001;
  ExpectRejected(o, &FeatureOptions::overlap_margin_px);
  o = FeatureOptions();
  o.row_begin = -1;
  ExpectRejected(o, &FeatureOptions::row_begin);
  o = FeatureOptions();
  o.row_begin = 100;
  o.row_end = 100;
  ExpectRejected(o, &FeatureOptions::row_end);
  // The constructor validates too.
  o = FeatureOptions();
  o.max_features = 0;
  EXPECT_THROW(FeatureExtractor{o}, InputError);
}

// A fine texture that the image resolves but the coarse pyramid levels cannot: a grating of
// period 2.4 px in both directions. The cascaded levels smooth it away (each 1.2 x step averages
// neighbours); the direct levels sample it with a bilinear 2 x 2 footprint whatever their scale,
// which aliases it into coarse moire patterns, on which FAST then finds corners that do not move
// with the image (docs/measurements.md, "An anti-aliased pyramid").
TEST(FeatureExtractor, CascadedPyramidDoesNotAliasFineTexture) {
  cv::Mat image(376, 1241, CV_8U);
  const double k = 2.0 * M_PI / 2.4;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      image.at<uint8_t>(y, x) =
          cv::saturate_cast<uint8_t>(128.0 + 100.0 * std::cos(k * x) * std::cos(k * y));
    }
  }
  auto coarse_keypoints = [&](PyramidMethod method) {
    FeatureOptions options;
    options.pyramid = method;
    options.max_features = 100000;  // no bucketing: count what FAST finds
    int coarse = 0;
    for (const cv::KeyPoint& kp :
         FeatureExtractor(options).Extract(image, CameraSide::kLeft).keypoints) {
      coarse += kp.octave >= 4 ? 1 : 0;
    }
    return coarse;
  };
  const int cascade = coarse_keypoints(PyramidMethod::kCascade);
  const int direct = coarse_keypoints(PyramidMethod::kDirect);
  std::printf("keypoints on octaves 4-7 of a 2.4 px grating: cascade %d, direct %d\n", cascade,
              direct);
  EXPECT_GT(direct, 200);
  EXPECT_LT(cascade * 10, direct);
}

}  // namespace
}  // namespace stereovo
