#include "backend/loop_candidates.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "backend/loop_world.h"

namespace stereovo {
namespace {

// Keyframes every `step` m around a circle of radius r, counter-clockwise, for `turns` turns.
std::vector<Pose> Ring(double r, double step, double turns) {
  std::vector<Pose> poses;
  const double dtheta = step / r;
  for (double theta = 0.0; theta <= turns * 2.0 * M_PI; theta += dtheta) {
    poses.push_back(test::CameraAt(Eigen::Vector3d(r * std::cos(theta), 0.0, r * std::sin(theta)),
                                   -theta));  // heading along the tangent
  }
  return poses;
}

TEST(LoopCandidates, PathLengthsAndDriftRadius) {
  std::vector<Pose> poses(3, Pose::Identity());
  poses[1].translation() = Eigen::Vector3d(3, 0, 4);
  poses[2].translation() = Eigen::Vector3d(3, 0, 10);
  const std::vector<double> path = PathLengths(poses);
  EXPECT_DOUBLE_EQ(path[0], 0.0);
  EXPECT_DOUBLE_EQ(path[1], 5.0);
  EXPECT_DOUBLE_EQ(path[2], 11.0);
  LoopOptions options;
  EXPECT_DOUBLE_EQ(DriftRadius(options, 0.0), 3.0);
  EXPECT_DOUBLE_EQ(DriftRadius(options, 500.0), 8.0);
  EXPECT_DOUBLE_EQ(DriftRadius(options, 1e6), options.max_radius_m);
}

TEST(LoopCandidates, ARevisitProposesTheSamePlaceOnly) {
  const std::vector<Pose> poses = Ring(40.0, 1.5, 1.2);
  const int per_turn = static_cast<int>(std::ceil(2.0 * M_PI * 40.0 / 1.5));
  LoopOptions options;
  const std::vector<LoopCandidate> candidates = FindLoopCandidates(poses, options);
  ASSERT_FALSE(candidates.empty());
  int last_b = -1;
  int per_b = 0;
  for (const LoopCandidate& c : candidates) {
    // Only the second turn revisits: b near or on it, a about one turn before (the radius,
    // 5.5 m, spans about 4 keyframes either side).
    EXPECT_GE(c.b, per_turn - 5);
    EXPECT_NEAR(c.b - c.a, per_turn, 5);
    EXPECT_GE(c.path_m, options.min_path_m);
    EXPECT_LE(c.distance_m, DriftRadius(options, c.path_m));
    per_b = c.b == last_b ? per_b + 1 : 1;
    EXPECT_LE(per_b, options.candidates_per_keyframe);
    last_b = c.b;
  }
  // Every keyframe of the second turn (after the first has 50 m behind it) gets its candidates.
  EXPECT_GE(static_cast<int>(candidates.size()),
            options.candidates_per_keyframe * (static_cast<int>(poses.size()) - per_turn - 1));
}

TEST(LoopCandidates, NearestFirstAndDeterministic) {
  const std::vector<Pose> poses = Ring(40.0, 1.5, 1.2);
  LoopOptions options;
  options.candidates_per_keyframe = 3;
  const std::vector<LoopCandidate> candidates = FindLoopCandidates(poses, options);
  for (size_t i = 1; i < candidates.size(); ++i) {
    if (candidates[i].b == candidates[i - 1].b) {
      EXPECT_LE(candidates[i - 1].distance_m, candidates[i].distance_m);
    }
  }
  const std::vector<LoopCandidate> again = FindLoopCandidates(poses, options);
  ASSERT_EQ(again.size(), candidates.size());
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].a, candidates[i].a);
    EXPECT_EQ(again[i].b, candidates[i].b);
  }
}

TEST(LoopCandidates, OppositeDirectionAndShortLoopsAreNotProposed) {
  // 100 m out along +z, then back along -z on the same line.
  std::vector<Pose> poses;
  for (int i = 0; i <= 100; ++i) poses.push_back(test::CameraAt(Eigen::Vector3d(0, 0, i), 0.0));
  for (int i = 100; i >= 0; --i) poses.push_back(test::CameraAt(Eigen::Vector3d(0, 0, i), M_PI));
  LoopOptions options;
  options.max_view_angle_deg = 90.0;
  EXPECT_TRUE(FindLoopCandidates(poses, options).empty());

  // A ring of 40 m circumference: revisits, but with less path between than min_path_m.
  EXPECT_TRUE(FindLoopCandidates(Ring(40.0 / (2.0 * M_PI), 0.5, 1.2), LoopOptions()).empty());
}

TEST(LoopCandidates, TheRadiusBoundsTheDriftAccepted) {
  // The keyframes from 12 m before the start on are displaced by 6 m (up): beyond 3 m + 1 % of
  // the 250 m between, within 3 m + 5 %.
  std::vector<Pose> poses = Ring(40.0, 1.5, 1.2);
  const size_t per_turn = static_cast<size_t>(std::ceil(2.0 * M_PI * 40.0 / 1.5));
  for (size_t k = per_turn - 8; k < poses.size(); ++k) poses[k].translation().y() -= 6.0;
  LoopOptions options;
  EXPECT_TRUE(FindLoopCandidates(poses, options).empty());
  options.drift_percent = 5.0;
  EXPECT_FALSE(FindLoopCandidates(poses, options).empty());
}

}  // namespace
}  // namespace stereovo
