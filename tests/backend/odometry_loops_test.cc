// Odometry in process with loop closure: a ring road rendered by synth/ and driven one and a
// quarter laps, in ba with the offline refinement, with and without loops, against the truth.
#include <algorithm>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>

#include "backend/loop_verification.h"
#include "backend/odometry.h"
#include "support/street_drive.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

const test::StreetDrive& Ring() {
  static const test::StreetDrive drive = test::RenderRingDrive(110, 22.0, 1.5, 4);
  return drive;
}

struct LoopRun {
  std::vector<Pose> poses;
  std::vector<LoopClosure> loops;
  BackendStats stats;
};

LoopRun RunRing(bool loops) {
  const test::StreetDrive& drive = Ring();
  OdometryOptions options;
  options.mode = OdometryMode::kBa;
  options.refine = true;
  options.loops.enable = loops;
  options.loops.refine = true;
  Odometry odometry(drive.camera, options);
  for (const StereoFrame& frame : drive.frames) {
    odometry.ProcessFeatures(odometry.frontend().Extract(frame));
  }
  odometry.Finish();
  return {odometry.Poses(), odometry.loops(), odometry.backend_stats()};
}

double MaxPositionError(const std::vector<Pose>& estimate, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, test::TranslationError(estimate[i], truth[i]));
  }
  return worst;
}

TEST(OdometryLoops, TheRingIsClosedAndRefinedAgainWithTheLoops) {
  const test::StreetDrive& drive = Ring();
  const LoopRun plain = RunRing(false);
  const LoopRun refined = RunRing(true);
  const double e_plain = MaxPositionError(plain.poses, drive.truth);
  const double e_refined = MaxPositionError(refined.poses, drive.truth);
  const LoopClosureStats& s = refined.stats.loops;
  std::printf(
      "ring: worst position error without loops %.3f m, with %.3f m; %d loops of %d candidates, "
      "%lld loop landmarks\n",
      e_plain, e_refined, s.accepted(), s.candidates, refined.stats.loops_refine.shared_landmarks);
  ASSERT_TRUE(s.ran);
  ASSERT_GT(s.accepted(), 0);
  EXPECT_TRUE(s.corrected);
  EXPECT_GT(refined.stats.loops_refine.blocks, 0);
  EXPECT_GT(refined.stats.loops_refine.shared_landmarks, 0);
  EXPECT_EQ(refined.poses.size(), drive.frames.size());
  // No false loop: each agrees with the truth's relative pose.
  for (const LoopClosure& loop : refined.loops) {
    const Pose truth = drive.truth[static_cast<size_t>(loop.frame_a)].inverse() *
                       drive.truth[static_cast<size_t>(loop.frame_b)];
    const PoseDifference d = DifferenceOf(loop.T_a_b, truth);
    EXPECT_LT(d.meters, 0.3) << loop.frame_a << "-" << loop.frame_b;
    EXPECT_LT(d.degrees, 1.0) << loop.frame_a << "-" << loop.frame_b;
  }
  EXPECT_LT(e_refined, 0.7 * e_plain);
}

}  // namespace
}  // namespace stereovo
