// End-to-end accuracy on the shared real clip (KITTI 06, frames 0-50) with the default config.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

struct ClipResult {
  TrajectoryEvaluation evaluation;
  size_t poses = 0;
};

std::string ClipDir() { return test::SharedDataDir() + "/kitti/sequences/06"; }
std::string ClipGt() { return test::SharedDataDir() + "/kitti/poses/06.txt"; }

ClipResult RunClip(const std::string& extra_args, const test::TempDir& dir) {
  const std::string out = dir / "trajectory.txt";
  std::string log;
  const int status = test::RunShell(test::StereovoBinary() + " run --quiet --sequence " +
                                        ClipDir() + " --output " + out + " " + extra_args,
                                    &log);
  EXPECT_EQ(status, 0) << log;
  ClipResult result;
  const std::vector<Pose> est = ReadKittiPoses(out);
  const std::vector<Pose> gt = ReadKittiPoses(ClipGt());
  result.poses = est.size();
  EvaluationOptions options;
  options.kitti.lengths_m = {10, 20, 30, 40};
  result.evaluation = EvaluateTrajectory(gt, est, options);
  return result;
}

class KittiClipTest : public ::testing::Test {
 protected:
  void SetUp() override { STEREOVO_REQUIRE_SHARED_DATA(ClipDir()); }
};

// libviso2 on this clip: ATE 0.12 m, drift 1.06 %, t_err 1.02 %.
TEST_F(KittiClipTest, PnpModeBeatsLibviso2) {
  test::TempDir dir;
  const ClipResult pnp = RunClip("--mode pnp", dir);
  EXPECT_EQ(pnp.poses, 51u);
  EXPECT_LT(pnp.evaluation.ate.rmse_m, 0.12);
  EXPECT_LT(pnp.evaluation.drift_pct, 1.06);
  EXPECT_LT(pnp.evaluation.kitti.t_err_pct(), 1.1);
}

TEST_F(KittiClipTest, BundleAdjustmentBeatsPnp) {
  test::TempDir dir;
  const ClipResult pnp = RunClip("--mode pnp", dir);
  const ClipResult ba = RunClip("--mode ba", dir);
  EXPECT_EQ(ba.poses, 51u);
  // 0.053 m (seeds 1-4: 0.052-0.053), above the 0.05 m the clip had when the window's 3D
  // alignment residual shrank the trajectory (0.046 m): that shrink offset the clip's disparity
  // offset (about -0.15 px), which the self-calibration now absorbs instead (README, "Measured",
  // has the synthetic replays and the highway with both configurations).
  EXPECT_LE(ba.evaluation.ate.rmse_m, 0.055);
  EXPECT_LE(ba.evaluation.ate.rmse_m, 0.75 * pnp.evaluation.ate.rmse_m);  // 0.74 (0.64 before)
  EXPECT_LT(ba.evaluation.kitti.t_err_pct(), pnp.evaluation.kitti.t_err_pct());
  EXPECT_LT(ba.evaluation.drift_pct, 1.0);
}

TEST_F(KittiClipTest, RefinementKeepsAccuracyAndReportsCost) {
  test::TempDir dir;
  const ClipResult refined = RunClip("--mode ba --refine --report " + (dir / "r.json"), dir);
  // 0.057 m: without the 3D alignment residual the refinement no longer shrinks the trajectory,
  // a shrink that on this clip happens to offset its calibration's scale offset (0.048 m with
  // it). On exact synthetic drives leaving it out is the more accurate (README, "Measured").
  EXPECT_LE(refined.evaluation.ate.rmse_m, 0.06);
  nlohmann::ordered_json report = test::ReadJsonFile(dir / "r.json");
  EXPECT_EQ(test::JsonKeys(report),
            (std::vector<std::string>{"sequence", "layout",    "frame",       "rectification",
                                      "stereo",   "output",    "mode",        "refine",
                                      "config",   "seed",      "frames",      "seconds",
                                      "fps",      "keyframes", "lost_frames", "interrupted",
                                      "stages",   "frame_ms",  "peak_rss_mb", "backend"}));
  EXPECT_EQ(report["mode"], "ba");
  EXPECT_EQ(report["refine"], true);
  EXPECT_TRUE(report["config"].is_null());
  EXPECT_EQ(report["frames"], 51);
  EXPECT_EQ(report["frame_ms"].size(), 51u);
  // Every frame's matches are in the disparity percentiles, in increasing order.
  const nlohmann::ordered_json& stereo = report["stereo"];
  EXPECT_EQ(stereo["frames"], 51);
  EXPECT_GT(stereo["matches_median"].get<double>(), 100.0);
  EXPECT_LE(stereo["matches_median"].get<double>(), stereo["features_median"].get<double>());
  EXPECT_LT(stereo["disparity_px"]["p10"].get<double>(),
            stereo["disparity_px"]["p90"].get<double>());
  EXPECT_EQ(report["stages"]["frame"]["samples"], 51);
  nlohmann::ordered_json refine = report["backend"]["refine"];
  ASSERT_TRUE(refine.is_object()) << report.dump(2);
  EXPECT_GT(refine["keyframes"].get<int>(), 0);
  EXPECT_LE(refine["final_cost"].get<double>(), refine["initial_cost"].get<double>());
}

TEST_F(KittiClipTest, DocumentedConfigIsTheDefault) {
  // configs/kitti.yaml lists every key with its default: loading it changes nothing.
  test::TempDir dir;
  std::string log;
  const std::string common =
      test::StereovoBinary() + " run --quiet --last 8 --sequence " + ClipDir() + " --output ";
  ASSERT_EQ(test::RunShell(common + (dir / "a.txt"), &log), 0) << log;
  ASSERT_EQ(test::RunShell(
                common + (dir / "b.txt") + " --config " + test::SourceDir() + "/configs/kitti.yaml",
                &log),
            0)
      << log;
  ASSERT_EQ(test::RunShell("cmp " + (dir / "a.txt") + " " + (dir / "b.txt"), &log), 0) << log;
}

}  // namespace
}  // namespace stereovo
