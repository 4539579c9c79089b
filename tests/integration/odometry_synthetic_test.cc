// End-to-end accuracy on a rendered synthetic drive with exact ground truth.
#include <map>
#include <string>

#include <gtest/gtest.h>

#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"
#include "test_support.h"

namespace stereovo {
namespace {

// A 100-frame drive (about 100 m, one turn) rendered with seed 7: both modes stay accurate and
// the bundle adjustment beats the frontend alone. Measured with the default configuration
// (--lengths 10,20,30,40): pnp t_err 0.164 %, ATE 0.047 m; ba t_err 0.147 %, ATE 0.039 m
// (seed 5: pnp 0.246 % / 0.055 m, ba 0.123 % / 0.026 m).
TEST(SyntheticOdometry, BundleAdjustmentBeatsPnpOnExactGroundTruth) {
  test::TempDir dir;
  SyntheticSequenceOptions synth;
  synth.frames = 100;
  synth.world.seed = 7;
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir / "synthetic", synth);
  const std::vector<Pose> gt = ReadKittiPoses(info.poses_path);
  std::string log;
  std::map<std::string, TrajectoryEvaluation> results;
  for (const char* mode : {"pnp", "ba"}) {
    const std::string out = dir / (std::string(mode) + ".txt");
    ASSERT_EQ(test::RunShell(test::StereovoBinary() + " run --quiet --mode " + mode +
                                 " --sequence " + info.sequence_dir + " --output " + out,
                             &log),
              0)
        << log;
    const std::vector<Pose> est = ReadKittiPoses(out);
    ASSERT_EQ(est.size(), gt.size());
    EvaluationOptions options;
    options.kitti.lengths_m = {10, 20, 30, 40};
    const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, options);
    ASSERT_GT(e.kitti.segment_count(), 0);
    EXPECT_LT(e.kitti.t_err_pct(), 0.5) << mode;
    EXPECT_LT(e.kitti.r_err_deg_per_100m(), 1.0) << mode;
    EXPECT_LT(e.drift_pct, 0.5) << mode;
    results[mode] = e;
  }
  const TrajectoryEvaluation& pnp = results["pnp"];
  const TrajectoryEvaluation& ba = results["ba"];
  EXPECT_LT(ba.kitti.t_err_pct(), pnp.kitti.t_err_pct());
  EXPECT_LT(ba.ate.rmse_m, pnp.ate.rmse_m);
}

}  // namespace
}  // namespace stereovo
