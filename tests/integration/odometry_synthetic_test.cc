// End-to-end accuracy on a rendered synthetic drive with exact ground truth.
#include <string>

#include <gtest/gtest.h>

#include "core/synthetic_options.h"
#include "core/synthetic_sequence_writer.h"
#include "core/trajectory_io.h"
#include "core/trajectory_metrics.h"
#include "test_support.h"

namespace stereovo {
namespace {

TEST(SyntheticOdometry, PnpShortSegmentErrorIsSmall) {
  test::TempDir dir;
  SyntheticSequenceOptions synth;
  synth.frames = 60;
  synth.world.seed = 7;
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir / "synthetic", synth);
  std::string log;
  for (const char* mode : {"pnp", "ba"}) {
    const std::string out = dir / (std::string(mode) + ".txt");
    ASSERT_EQ(test::RunShell(test::StereovoBinary() + " run --quiet --mode " + mode +
                                 " --sequence " + info.sequence_dir + " --output " + out,
                             &log),
              0)
        << log;
    const std::vector<Pose> gt = ReadKittiPoses(info.poses_path);
    const std::vector<Pose> est = ReadKittiPoses(out);
    ASSERT_EQ(est.size(), gt.size());
    EvaluationOptions options;
    options.kitti.lengths_m = {10, 20, 30, 40};
    const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
    ASSERT_GT(e.kitti.segment_count(), 0);
    EXPECT_LT(e.kitti.t_err_pct(), 1.0) << mode;
    EXPECT_LT(e.kitti.r_err_deg_per_100m(), 1.5) << mode;
    EXPECT_LT(e.drift_pct, 1.5) << mode;
  }
}

}  // namespace
}  // namespace stereovo
