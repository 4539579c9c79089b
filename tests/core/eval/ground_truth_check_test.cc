#include "core/eval/ground_truth_check.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

// A drive of `n` frames, 1.2 m each, with a rotation rate that wobbles by ~3e-4 rad per frame
// as a real car's does, except that motions flat_first .. flat_last - 1 (motion m: pose m to
// m + 1) keep the rate of motion flat_first - 1.
std::vector<Pose> Drive(int n, int flat_first, int flat_last, double step_m, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> wobble(0.0, 3e-4);
  std::vector<Pose> poses{Pose::Identity()};
  Eigen::Vector3d rate(0.0, 0.004, 0.0);
  for (int i = 1; i < n; ++i) {
    const int motion = i - 1;  // pose motion -> motion + 1
    if (motion < flat_first || motion >= flat_last) {
      rate += Eigen::Vector3d(wobble(rng), wobble(rng), wobble(rng));
    }
    Pose d = Pose::Identity();
    d.linear() = ExpSO3(rate);
    d.translation() = Eigen::Vector3d(0.0, 0.0, step_m);
    poses.push_back(poses.back() * d);
  }
  return poses;
}

TEST(GroundTruthCheck, FindsAConstantRateStretchAndNothingElse) {
  // Motions 39 .. 51 share one rate: poses 39 .. 52 lie on one arc.
  const std::vector<Pose> gt = Drive(200, 40, 52, 1.2, 3);
  const std::vector<FrameRange> found = FindConstantRateStretches(gt);
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].first, 39);
  EXPECT_EQ(found[0].last, 52);
  EXPECT_EQ(FormatFrameRanges(found), "frames 39-52");
}

TEST(GroundTruthCheck, RealisticMotionIsNotFlagged) {
  EXPECT_TRUE(FindConstantRateStretches(Drive(500, 0, 0, 1.2, 5)).empty());
}

TEST(GroundTruthCheck, SmoothGroundTruthIsNotFlagged) {
  // A synthetic drive: straights and arcs at constant rates everywhere, by design.
  std::vector<Pose> gt = Drive(300, 0, 300, 1.2, 11);
  EXPECT_TRUE(FindConstantRateStretches(gt).empty());
}

TEST(GroundTruthCheck, StandingStillIsNotFlagged) {
  // A stop: the pose does not change at all, which is not an interpolation artefact.
  std::vector<Pose> gt = Drive(50, 0, 0, 1.2, 7);
  for (int i = 0; i < 30; ++i) gt.push_back(gt.back());
  EXPECT_TRUE(FindConstantRateStretches(gt).empty());
}

TEST(GroundTruthCheck, ShortStretchesAndShortInputs) {
  // Four alike motions (19 .. 22) are five poses: below min_frames (6).
  EXPECT_TRUE(FindConstantRateStretches(Drive(100, 20, 23, 1.2, 9)).empty());
  EXPECT_EQ(FindConstantRateStretches(Drive(100, 20, 24, 1.2, 9)).size(), 1u);
  EXPECT_TRUE(FindConstantRateStretches({}).empty());
  EXPECT_TRUE(FindConstantRateStretches({Pose::Identity()}).empty());
}

TEST(GroundTruthCheck, OptionsAreValidated) {
  GroundTruthCheckOptions o;
  o.min_frames = 2;
  EXPECT_THROW(FindConstantRateStretches({}, o), InputError);
  o = GroundTruthCheckOptions();
  o.max_rate_change_rad = -1.0;
  EXPECT_THROW(o.Validate(), InputError);
}

TEST(GroundTruthCheck, KittiSequence06StartsInterpolated) {
  // The shared clip's ground truth: frames 0-11 turn at one rate to 1.2e-5 rad per frame; from
  // frame 12 on it changes by 1e-4 to 2e-3 rad per frame, as a driving car's does.
  const std::string path = test::SharedDataDir() + "/kitti/poses/06.txt";
  STEREOVO_REQUIRE_SHARED_DATA(path);
  const std::vector<FrameRange> found = FindConstantRateStretches(ReadKittiPoses(path));
  ASSERT_EQ(found.size(), 1u);
  EXPECT_EQ(found[0].first, 0);
  EXPECT_EQ(found[0].last, 11);
}

}  // namespace
}  // namespace stereovo
