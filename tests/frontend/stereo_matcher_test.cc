#include "frontend/stereo_matcher.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "frontend/diagnostics/row_offset.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 360;

struct Pair {
  cv::Mat left, right;
};

// A fronto-parallel textured plane: the right image is the left one moved left by `disparity`.
Pair MakePair(double disparity, uint64_t seed, int interpolation = cv::INTER_CUBIC) {
  const cv::Mat texture = test::MakeTexture(cv::Size(kWidth + 64, kHeight), seed);
  return {texture(cv::Rect(0, 0, kWidth, kHeight)).clone(),
          test::ShiftX(texture, -disparity, kWidth, interpolation)};
}

StereoFeatures MatchPair(const Pair& pair, const StereoCamera& cam, const StereoOptions& so,
                         FeatureSet* right_out = nullptr) {
  FeatureOptions fo;
  fo.type = FeatureType::kFastOrb;
  fo.max_features = 1000;
  const FeatureExtractor extractor(fo);
  FeatureSet left = extractor.Extract(pair.left, CameraSide::kLeft);
  FeatureSet right = extractor.Extract(pair.right, CameraSide::kRight);
  if (right_out) *right_out = right;
  const StereoMatcher matcher(cam, so, true);
  return matcher.Match(pair.left, pair.right, std::move(left), right);
}

struct DisparityStats {
  int possible = 0;  // left keypoints whose right correspondence lies in the right image's ROI
  int matched = 0;   // left keypoints with a stereo match
  std::vector<double> abs_error;
};

DisparityStats Evaluate(const StereoFeatures& sf, double disparity) {
  FeatureOptions fo;
  DisparityStats s;
  const double right_limit = kWidth - fo.border_px - fo.overlap_margin_px;
  for (size_t i = 0; i < sf.size(); ++i) {
    const double u = sf.left.keypoints[i].pt.x;
    if (u - disparity <= right_limit) ++s.possible;
    if (!sf.HasDepth(i)) continue;
    ++s.matched;
    s.abs_error.push_back(std::abs(u - sf.u_right[i] - disparity));
  }
  return s;
}

TEST(StereoMatcher, IntegerShiftMatchesMostKeypoints) {
  const double d = 12.0;
  const StereoCamera cam = test::MakeCamera(kWidth, kHeight);
  const StereoFeatures sf = MatchPair(MakePair(d, 21, cv::INTER_LINEAR), cam, StereoOptions());
  ASSERT_EQ(sf.u_right.size(), sf.size());
  ASSERT_EQ(sf.points.size(), sf.size());
  ASSERT_EQ(sf.trusted.size(), sf.size());
  const DisparityStats s = Evaluate(sf, d);
  ASSERT_GT(s.possible, 300);
  EXPECT_GT(s.matched, s.possible / 2) << s.matched << " of " << s.possible;
  EXPECT_EQ(sf.CountWithDepth(), s.matched);
  EXPECT_LT(test::Median(s.abs_error), 0.1);
  // Almost no gross mismatches.
  const auto gross =
      std::count_if(s.abs_error.begin(), s.abs_error.end(), [](double e) { return e > 1.0; });
  EXPECT_LE(gross, s.matched / 50);
}

TEST(StereoMatcher, FractionalShiftSubpixelAccuracy) {
  const double d = 7.4;
  const StereoCamera cam = test::MakeCamera(kWidth, kHeight);
  const Pair pair = MakePair(d, 22, cv::INTER_CUBIC);
  StereoOptions so;
  so.subpixel = true;
  const DisparityStats with = Evaluate(MatchPair(pair, cam, so), d);
  ASSERT_GT(with.matched, with.possible / 2) << with.matched << " of " << with.possible;
  const double median_with = test::Median(with.abs_error);
  EXPECT_LT(median_with, 0.15);
  // Without refinement the disparity is quantized by the detector: about 0.4 px off.
  so.subpixel = false;
  const DisparityStats without = Evaluate(MatchPair(pair, cam, so), d);
  ASSERT_GT(without.matched, 0);
  EXPECT_LT(median_with, test::Median(without.abs_error));
}

TEST(StereoMatcher, TriangulatesDepthAndTrust) {
  const double d = 12.0;
  StereoCamera cam = test::MakeCamera(kWidth, kHeight, 500.0, 0.5);
  const Pair pair = MakePair(d, 23, cv::INTER_LINEAR);
  // z = f b / d = 500 * 0.5 / 12 = 20.8 m = 41.7 baselines.
  StereoOptions so;
  so.max_depth_baselines = 50.0;
  const StereoFeatures near = MatchPair(pair, cam, so);
  ASSERT_GT(near.CountWithDepth(), 100);
  int trusted = 0;
  std::vector<double> depth_error;
  for (size_t i = 0; i < near.size(); ++i) {
    if (!near.HasDepth(i)) {
      EXPECT_FALSE(near.trusted[i]);
      continue;
    }
    const cv::Point2f& p = near.left.keypoints[i].pt;
    const double disp = p.x - near.u_right[i];
    const Eigen::Vector3d& X = near.points[i];
    EXPECT_NEAR(X.z(), cam.fx * cam.baseline / disp, 1e-9);
    EXPECT_NEAR(cam.Project(X).x(), p.x, 1e-6);  // the point lies on the left pixel's ray
    EXPECT_NEAR(cam.Project(X).y(), p.y, 1e-6);
    depth_error.push_back(std::abs(X.z() - cam.fx * cam.baseline / d));
    trusted += near.trusted[i];
  }
  EXPECT_LT(test::Median(depth_error), 0.2);  // 0.1 px of disparity is 0.17 m here
  EXPECT_EQ(trusted, near.CountWithDepth());  // all within 50 baselines
  // With the limit at 40 baselines (20 m) the same points are too far to be trusted.
  so.max_depth_baselines = 40.0;
  const StereoFeatures far = MatchPair(pair, cam, so);
  int far_trusted = 0;
  for (size_t i = 0; i < far.size(); ++i) {
    if (far.HasDepth(i) && far.trusted[i]) {
      ++far_trusted;
      EXPECT_LE(far.points[i].z(), 40.0 * cam.baseline);
    }
  }
  EXPECT_GT(far.CountWithDepth(), 100);
  EXPECT_LE(far_trusted, far.CountWithDepth() / 50);  // only gross disparity errors
}

TEST(StereoMatcher, ZeroDisparityGivesNoMatches) {
  const StereoCamera cam = test::MakeCamera(kWidth, kHeight);
  const cv::Mat image = test::MakeTexture(cv::Size(kWidth, kHeight), 24);
  StereoOptions so;
  so.min_disparity_px = 1.0;
  const StereoFeatures sf = MatchPair({image, image.clone()}, cam, so);
  ASSERT_GT(sf.size(), 300u);
  EXPECT_EQ(sf.CountWithDepth(), 0);
  for (bool t : sf.trusted) EXPECT_FALSE(t);
}

TEST(StereoMatcher, DisparityRangeIsRespected) {
  const double d = 12.0;
  const StereoCamera cam = test::MakeCamera(kWidth, kHeight);
  StereoOptions so;
  so.max_disparity_px = 10.0;  // the true disparity is beyond the search range
  const StereoFeatures sf = MatchPair(MakePair(d, 25, cv::INTER_LINEAR), cam, so);
  for (size_t i = 0; i < sf.size(); ++i) {
    if (!sf.HasDepth(i)) continue;
    const double disp = sf.left.keypoints[i].pt.x - sf.u_right[i];
    EXPECT_GE(disp, so.min_disparity_px);
    EXPECT_LE(disp, so.max_disparity_px);
  }
  EXPECT_LE(sf.CountWithDepth(), static_cast<int>(sf.size()) / 50);
}

// The right camera's principal point `offset` px right of the left one's: the right image is
// the ideal one moved right by `offset`, so the image disparity is the true one minus `offset`.
// With camera.right_cx_offset set, the matches carry the true disparity, and a far point whose
// image disparity is negative is still matched.
TEST(StereoMatcher, RightPrincipalPointOffsetIsRemoved) {
  for (const auto& [d, offset] : {std::pair{12.0, 2.5}, std::pair{2.0, 3.5}}) {
    StereoCamera cam = test::MakeCamera(kWidth, kHeight);
    cam.right_cx_offset = offset;
    const Pair pair = MakePair(d - offset, 27, cv::INTER_CUBIC);
    StereoOptions so;
    so.subpixel = true;
    const StereoFeatures sf = MatchPair(pair, cam, so);
    const DisparityStats s = Evaluate(sf, d);
    ASSERT_GT(s.matched, s.possible / 2) << "d " << d << ": " << s.matched << " of " << s.possible;
    EXPECT_LT(test::Median(s.abs_error), 0.15) << "d " << d;
    // The row offsets start Lucas-Kanade at the right image's column, u_right + offset: the rows
    // agree, and (3.5 px off) a start at u_right would be dropped as a failed track.
    const std::vector<RowOffset> rows = MeasureRowOffsets(pair.left, pair.right, sf, offset);
    ASSERT_GT(rows.size(), 100u) << "d " << d;
    std::vector<double> dy;
    for (const RowOffset& r : rows) dy.push_back(std::abs(r.dy));
    EXPECT_LT(test::Median(dy), 0.05) << "d " << d;
    if (offset > 1.5) {
      EXPECT_LT(MeasureRowOffsets(pair.left, pair.right, sf, 0.0).size(), rows.size() / 4);
    }
    for (const StereoMethod method : {StereoMethod::kBm, StereoMethod::kSgbm}) {
      StereoOptions dense = so;
      dense.method = method;
      dense.max_disparity_px = 48.0;
      const DisparityStats sd = Evaluate(MatchPair(pair, cam, dense), d);
      ASSERT_GT(sd.matched, 100) << "d " << d << ", " << ToName(method);
      EXPECT_LT(test::Median(sd.abs_error), 0.5) << "d " << d << ", " << ToName(method);
    }
  }
}

class DenseStereo : public ::testing::TestWithParam<StereoMethod> {};

TEST_P(DenseStereo, DisparityMatchesShift) {
  const double d = 12.0;
  const StereoCamera cam = test::MakeCamera(kWidth, kHeight);
  const Pair pair = MakePair(d, 26, cv::INTER_LINEAR);
  StereoOptions so;
  so.method = GetParam();
  so.max_disparity_px = 48.0;
  const StereoMatcher matcher(cam, so, true);
  const cv::Mat disp = matcher.DenseDisparity(pair.left, pair.right);
  ASSERT_EQ(disp.type(), CV_32F);
  ASSERT_EQ(disp.size(), pair.left.size());
  // Central region, clear of the left band where no disparity can be searched.
  std::vector<float> valid;
  int invalid = 0;
  for (int v = 60; v < kHeight - 60; ++v) {
    for (int u = 120; u < kWidth - 60; ++u) {
      const float x = disp.at<float>(v, u);
      if (x > 0.0f)
        valid.push_back(x);
      else
        ++invalid;
    }
  }
  ASSERT_GT(valid.size(), 10u * static_cast<size_t>(invalid));
  std::vector<double> err;
  for (float x : valid) err.push_back(std::abs(x - d));
  EXPECT_LT(test::Median(err), 0.5);
  // Where no disparity can be searched (u < number of disparities) values are invalid, <= 0.
  for (int v = 60; v < kHeight - 60; v += 10) EXPECT_LE(disp.at<float>(v, 10), 0.0f);

  // Match() samples the dense map at the left keypoints.
  FeatureOptions fo;
  const FeatureExtractor extractor(fo);
  const StereoFeatures sf = matcher.Match(
      pair.left, pair.right, extractor.Extract(pair.left, CameraSide::kLeft), FeatureSet());
  ASSERT_GT(sf.CountWithDepth(), 100);
  std::vector<double> kp_err;
  for (size_t i = 0; i < sf.size(); ++i) {
    if (sf.HasDepth(i)) kp_err.push_back(std::abs(sf.left.keypoints[i].pt.x - sf.u_right[i] - d));
  }
  EXPECT_LT(test::Median(kp_err), 0.5);
}

INSTANTIATE_TEST_SUITE_P(BmAndSgbm, DenseStereo,
                         ::testing::Values(StereoMethod::kBm, StereoMethod::kSgbm));

// Validate() names the bad field (the key bound to it is checked in odometry_config_test.cc).
TEST(StereoOptions, ValidateNamesTheField) {
  EXPECT_NO_THROW(StereoOptions().Validate());
  auto expect_field = [](const StereoOptions& o, const void* field) {
    try {
      o.Validate();
      ADD_FAILURE() << "expected OptionError";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.field(), field) << e.what();
    }
  };
  StereoOptions o;
  o.min_disparity_px = 0.0;
  expect_field(o, &o.min_disparity_px);
  o = StereoOptions();
  o.ratio = 1.5;
  expect_field(o, &o.ratio);
  o = StereoOptions();
  o.dense_block_size = 8;
  expect_field(o, &o.dense_block_size);
  o = StereoOptions();
  o.max_depth_baselines = 1.0;
  expect_field(o, &o.max_depth_baselines);
}

TEST(DescriptorDistance, HammingAndL2) {
  cv::Mat a = cv::Mat::zeros(2, 32, CV_8U);
  a.at<uchar>(1, 0) = 0xFF;
  a.at<uchar>(1, 5) = 0x01;
  EXPECT_EQ(DescriptorDistance(a, 0, a, 1), 9.0);
  EXPECT_EQ(DescriptorDistance(a, 1, a, 1), 0.0);
  cv::Mat f = cv::Mat::zeros(2, 128, CV_32F);
  f.at<float>(1, 3) = 3.0f;
  f.at<float>(1, 100) = 4.0f;
  EXPECT_NEAR(DescriptorDistance(f, 0, f, 1), 5.0, 1e-12);
}

}  // namespace
}  // namespace stereovo
