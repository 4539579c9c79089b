#include "frontend/map_matcher.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

// Keypoints on a 12 px grid with random 256-bit descriptors (pairwise Hamming ~128).
StereoFeatures GridFeatures(const StereoCamera& cam, uint64_t seed, int octave = 0) {
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> byte(0, 255);
  StereoFeatures f;
  for (int v = 40; v < cam.height - 40; v += 12) {
    for (int u = 40; u < cam.width - 40; u += 12) {
      cv::KeyPoint kp(cv::Point2f(static_cast<float>(u), static_cast<float>(v)), 31.0f);
      kp.octave = octave;
      f.left.keypoints.push_back(kp);
    }
  }
  f.left.descriptors.create(static_cast<int>(f.left.keypoints.size()), 32, CV_8U);
  for (int r = 0; r < f.left.descriptors.rows; ++r) {
    for (int c = 0; c < 32; ++c) f.left.descriptors.at<uchar>(r, c) = static_cast<uchar>(byte(rng));
  }
  f.u_right.assign(f.size(), -1.0f);
  f.points.assign(f.size(), Eigen::Vector3d::Zero());
  f.trusted.assign(f.size(), false);
  return f;
}

// Map points on the rays of the features (depth 10 m), offset by `du` pixels, with the
// features' own descriptors.
std::vector<MapPoint> MapFromFeatures(const StereoCamera& cam, const StereoFeatures& f,
                                      double du = 0.0, int octave = 0) {
  std::vector<MapPoint> map;
  for (size_t i = 0; i < f.size(); ++i) {
    MapPoint mp;
    mp.id = static_cast<int>(i);
    mp.p_w = cam.BackProject(f.left.keypoints[i].pt.x + du, f.left.keypoints[i].pt.y, 10.0);
    mp.descriptor = f.left.descriptors.row(static_cast<int>(i)).clone();
    mp.octave = octave;
    map.push_back(mp);
  }
  return map;
}

cv::Mat FlipBits(const cv::Mat& d, int bits) {
  cv::Mat out = d.clone();
  for (int b = 0; b < bits; ++b) out.at<uchar>(0, b / 8) ^= static_cast<uchar>(1u << (b % 8));
  return out;
}

TEST(MatchByProjection, FindsOwnFeatureWithIdentityPose) {
  const StereoCamera cam = test::MakeCamera();
  const StereoFeatures f = GridFeatures(cam, 71);
  const auto map = MapFromFeatures(cam, f);
  const auto matches = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions());
  ASSERT_EQ(matches.size(), map.size());
  for (const Match& m : matches) EXPECT_EQ(m.first, m.second);
}

TEST(MatchByProjection, UsesThePose) {
  const StereoCamera cam = test::MakeCamera();
  const StereoFeatures f = GridFeatures(cam, 72);
  // Map points expressed in a world frame where the camera sits 1 m to the right.
  Pose T_c_w = Pose::Identity();
  T_c_w.translation() = Eigen::Vector3d(-1.0, 0.0, 0.0);
  std::vector<MapPoint> map = MapFromFeatures(cam, f);
  for (MapPoint& mp : map) mp.p_w = T_c_w.inverse() * mp.p_w;
  const auto good = MatchByProjection(cam, map, T_c_w, f, 5.0, MatcherOptions());
  EXPECT_EQ(good.size(), map.size());
  // With the identity instead the projections are 50 px off.
  EXPECT_TRUE(MatchByProjection(cam, map, Pose::Identity(), f, 5.0, MatcherOptions()).empty());
}

TEST(MatchByProjection, RespectsRadiusScaledByOctave) {
  const StereoCamera cam = test::MakeCamera();
  // Projections 10 px to the right of their own feature.
  const StereoFeatures f0 = GridFeatures(cam, 73, 0);
  EXPECT_TRUE(MatchByProjection(cam, MapFromFeatures(cam, f0, 10.0, 0), Pose::Identity(), f0, 8.0,
                                MatcherOptions())
                  .empty());
  const auto wide = MatchByProjection(cam, MapFromFeatures(cam, f0, 10.0, 0), Pose::Identity(), f0,
                                      10.5, MatcherOptions());
  EXPECT_GT(wide.size(), f0.size() * 9 / 10);  // all but those projecting outside the image
  for (const Match& m : wide) EXPECT_EQ(m.first, m.second);
  // At octave 2 the radius grows by 1.2^2: 8 px becomes 11.5 px.
  const StereoFeatures f2 = GridFeatures(cam, 73, 2);
  const auto scaled = MatchByProjection(cam, MapFromFeatures(cam, f2, 10.0, 2), Pose::Identity(),
                                        f2, 8.0, MatcherOptions());
  EXPECT_EQ(scaled.size(), wide.size());
  // Octaves more than one level apart are not compared.
  EXPECT_TRUE(MatchByProjection(cam, MapFromFeatures(cam, f2, 0.0, 0), Pose::Identity(), f2, 15.0,
                                MatcherOptions())
                  .empty());
}

TEST(MatchByProjection, RejectsDistantDescriptorsAndPointsOutOfView) {
  const StereoCamera cam = test::MakeCamera();
  const StereoFeatures f = GridFeatures(cam, 74);
  std::vector<MapPoint> map = MapFromFeatures(cam, f);
  map[0].descriptor = FlipBits(map[0].descriptor, 80);  // beyond max_hamming = 64
  map[1].p_w.z() = -map[1].p_w.z();                     // behind the camera
  map[2].p_w = Eigen::Vector3d(100.0, 0.0, 10.0);       // outside the image
  const auto matches = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions());
  EXPECT_EQ(matches.size(), map.size() - 3);
  for (const Match& m : matches) EXPECT_GE(m.first, 3);
}

TEST(MatchByProjection, ResolvesConflictsOneToOne) {
  const StereoCamera cam = test::MakeCamera();
  const StereoFeatures f = GridFeatures(cam, 75);
  std::vector<MapPoint> map = MapFromFeatures(cam, f);
  // Map point 0 is a weaker copy of feature 5 (10 bits off) projecting at feature 5, listed
  // before the exact one: the closer descriptor keeps the feature whatever the order.
  map[0].descriptor = FlipBits(map[5].descriptor, 10);
  map[0].p_w = map[5].p_w;
  const auto matches = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions());
  std::vector<int> claimed(f.size(), 0);
  for (const Match& m : matches) ++claimed[m.second];
  for (int c : claimed) EXPECT_LE(c, 1);
  EXPECT_NE(std::find(matches.begin(), matches.end(), Match(5, 5)), matches.end());
  EXPECT_EQ(
      std::find_if(matches.begin(), matches.end(), [](const Match& m) { return m.first == 0; }),
      matches.end());
  EXPECT_EQ(matches.size(), map.size() - 1);
}

TEST(MatchByProjection, RatioTestRejectsAmbiguousNeighbours) {
  const StereoCamera cam = test::MakeCamera();
  StereoFeatures f = GridFeatures(cam, 76);
  // Feature 1 (12 px right of feature 0) gets feature 0's descriptor with bits 0-10 flipped.
  FlipBits(f.left.descriptors.row(0), 11).copyTo(f.left.descriptors.row(1));
  std::vector<MapPoint> map = MapFromFeatures(cam, f);
  map.resize(1);  // one map point, projecting onto feature 0
  // 0 bits from feature 0, 11 from feature 1: unambiguous.
  auto m = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], Match(0, 0));
  // Bits 0-9 flipped: 10 from feature 0, 1 from feature 1, so feature 1 wins.
  map[0].descriptor = FlipBits(f.left.descriptors.row(0), 10);
  m = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], Match(0, 1));
  // Bits 0-4 flipped: 5 vs 6 fails the 0.8 ratio, passes 0.9.
  map[0].descriptor = FlipBits(f.left.descriptors.row(0), 5);
  EXPECT_TRUE(MatchByProjection(cam, map, Pose::Identity(), f, 15.0, MatcherOptions()).empty());
  MatcherOptions loose;
  loose.ratio = 0.9;
  m = MatchByProjection(cam, map, Pose::Identity(), f, 15.0, loose);
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], Match(0, 0));
  // A small radius leaves feature 1 out of the search: no second candidate, no ratio test.
  m = MatchByProjection(cam, map, Pose::Identity(), f, 5.0, MatcherOptions());
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0], Match(0, 0));
}

TEST(MatchByDescriptor, RatioTestAndCrossCheck) {
  const StereoCamera cam = test::MakeCamera();
  StereoFeatures f = GridFeatures(cam, 77);
  std::vector<MapPoint> map = MapFromFeatures(cam, f, 200.0);  // positions do not matter here
  // Unique descriptors: every map point finds its feature.
  auto matches = MatchByDescriptor(map, f, MatcherOptions());
  ASSERT_EQ(matches.size(), map.size());
  for (const Match& m : matches) EXPECT_EQ(m.first, m.second);
  // Feature 1 becomes a near copy of feature 0 (6 bits apart): map point 0 is 0 vs 6 (passes),
  // a map point 3 bits from each side fails the ratio test.
  FlipBits(f.left.descriptors.row(0), 6).copyTo(f.left.descriptors.row(1));
  std::vector<MapPoint> amb(1, map[0]);
  amb[0].descriptor = FlipBits(f.left.descriptors.row(0), 3);
  EXPECT_TRUE(MatchByDescriptor(amb, f, MatcherOptions()).empty());
  MatcherOptions loose;
  loose.ratio = 1.0;
  EXPECT_EQ(MatchByDescriptor(amb, f, loose).size(), 1u);
  // Too distant: rejected by max_hamming.
  amb[0].descriptor = FlipBits(f.left.descriptors.row(5), 70);
  EXPECT_TRUE(MatchByDescriptor(amb, f, loose).empty());
  // Cross check: two map points both nearest to feature 7; only the mutual pair survives.
  std::vector<MapPoint> two(2, map[7]);
  two[1].descriptor = FlipBits(map[7].descriptor, 4);
  MatcherOptions cc;
  cc.cross_check = true;
  matches = MatchByDescriptor(two, f, cc);
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0], Match(0, 7));
  // Without cross check one-to-one resolution gives the same answer.
  matches = MatchByDescriptor(two, f, MatcherOptions());
  ASSERT_EQ(matches.size(), 1u);
  EXPECT_EQ(matches[0], Match(0, 7));
  // Fewer than two current features: nothing to compare against.
  StereoFeatures one = f;
  one.left.keypoints.resize(1);
  one.left.descriptors = f.left.descriptors.rowRange(0, 1).clone();
  one.u_right.resize(1);
  EXPECT_TRUE(MatchByDescriptor(map, one, MatcherOptions()).empty());
}

}  // namespace
}  // namespace stereovo
