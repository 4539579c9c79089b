// Odometry in process: a short street drive rendered by synth/, fed frame by frame in both modes
// and compared with its exact ground truth; determinism, and a black frame in the middle.
#include "backend/odometry.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/util/enum_names.h"
#include "support/street_drive.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr int kFrames = 24;
constexpr int kBlackFrame = 12;

// The street drive, rendered once for the file.
const test::StreetDrive& StreetDrive() {
  static const test::StreetDrive drive = test::RenderStreetDrive(kFrames, 3);
  return drive;
}

struct RunResult {
  std::vector<Pose> poses;  // T_w_c
  int lost_frames = 0;
  int keyframes = 0;
};

// Runs the odometry over the drive; frame `black_frame` (if any) is replaced by a black pair.
RunResult RunOdometry(const test::StreetDrive& drive, OdometryMode mode, int black_frame = -1) {
  OdometryOptions options;
  options.mode = mode;
  Odometry odometry(drive.camera, options);
  for (const StereoFrame& frame : drive.frames) {
    StereoFrame input = frame;
    if (frame.index == black_frame) {
      input.left = cv::Mat::zeros(frame.left.size(), CV_8UC1);
      input.right = cv::Mat::zeros(frame.right.size(), CV_8UC1);
    }
    odometry.ProcessFeatures(odometry.frontend().Extract(input));
  }
  odometry.Finish();
  EXPECT_EQ(odometry.num_frames(), drive.frames.size());
  return {odometry.Poses(), odometry.lost_frames(), odometry.num_keyframes()};
}

// The run of each mode on the unchanged drive, made once for the tests that only read it.
const RunResult& CleanRun(OdometryMode mode) {
  static std::map<OdometryMode, RunResult> runs;
  auto it = runs.find(mode);
  if (it == runs.end()) it = runs.emplace(mode, RunOdometry(StreetDrive(), mode)).first;
  return it->second;
}

// Largest position error (m) over frames [first, end), and rotation error (degrees) over all.
double MaxPositionError(const std::vector<Pose>& estimate, const std::vector<Pose>& truth,
                        size_t first = 0) {
  double worst = 0.0;
  for (size_t i = first; i < truth.size(); ++i) {
    worst = std::max(worst, test::TranslationError(estimate[i], truth[i]));
  }
  return worst;
}

double MaxRotationErrorDeg(const std::vector<Pose>& estimate, const std::vector<Pose>& truth) {
  double worst = 0.0;
  for (size_t i = 0; i < truth.size(); ++i) {
    worst = std::max(worst, test::RotationErrorDeg(estimate[i], truth[i]));
  }
  return worst;
}

// A mode and the largest errors it may make on the drive (11.5 m). Measured: pnp 0.126 m and
// 0.137 deg, ba 0.031 m and 0.034 deg; with the black frame pnp 0.125 m, ba 0.034 m.
struct ModeCase {
  OdometryMode mode;
  double max_position_m;
  double max_rotation_deg;
};

class OdometryDriveTest : public ::testing::TestWithParam<ModeCase> {};

TEST_P(OdometryDriveTest, EveryFrameGetsAPoseCloseToTheTruth) {
  const test::StreetDrive& drive = StreetDrive();
  const ModeCase& c = GetParam();
  const RunResult& run = CleanRun(c.mode);
  ASSERT_EQ(run.poses.size(), drive.truth.size());
  EXPECT_EQ(run.poses.front().matrix(), Pose::Identity().matrix());
  EXPECT_EQ(run.lost_frames, 0);
  EXPECT_GE(run.keyframes, 2);
  EXPECT_LT(MaxPositionError(run.poses, drive.truth), c.max_position_m);
  EXPECT_LT(MaxRotationErrorDeg(run.poses, drive.truth), c.max_rotation_deg);
}

TEST_P(OdometryDriveTest, TwoRunsAreBitIdentical) {
  const test::StreetDrive& drive = StreetDrive();
  const RunResult& a = CleanRun(GetParam().mode);
  const RunResult b = RunOdometry(drive, GetParam().mode);
  ASSERT_EQ(a.poses.size(), b.poses.size());
  for (size_t i = 0; i < a.poses.size(); ++i) {
    EXPECT_EQ(a.poses[i].matrix(), b.poses[i].matrix()) << "frame " << i;
  }
  EXPECT_EQ(a.keyframes, b.keyframes);
}

// The black frame is lost and keeps the constant-velocity prediction; the next one tracks
// against the map again, and the drive ends where it should.
TEST_P(OdometryDriveTest, BlackFrameIsLostAndTheDriveGoesOn) {
  const test::StreetDrive& drive = StreetDrive();
  const ModeCase& c = GetParam();
  const RunResult run = RunOdometry(drive, c.mode, kBlackFrame);
  ASSERT_EQ(run.poses.size(), drive.truth.size());
  for (const Pose& p : run.poses) EXPECT_TRUE(p.matrix().allFinite());
  EXPECT_EQ(run.lost_frames, 1);
  EXPECT_LT(MaxPositionError(run.poses, drive.truth, kBlackFrame + 1), c.max_position_m);
}

INSTANTIATE_TEST_SUITE_P(Modes, OdometryDriveTest,
                         ::testing::Values(ModeCase{OdometryMode::kPnp, 0.2, 0.25},
                                           ModeCase{OdometryMode::kBa, 0.06, 0.08}),
                         [](const ::testing::TestParamInfo<ModeCase>& info) {
                           return std::string(ToName(info.param.mode));
                         });

}  // namespace
}  // namespace stereovo
