// `stereovo compare` on the shared EuRoC clip (../shared/data/euroc/V1_01_micro): it opens every
// layout `run` opens and takes the ground truth `eval` takes, here the clip's TUM file of the
// body, paired with the frames by time. 20 of the clip's 60 frames keep it short.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::string ClipDir() { return test::SharedDataDir() + "/euroc/V1_01_micro"; }

class CompareCommandTest : public ::testing::Test {
 protected:
  void SetUp() override { STEREOVO_REQUIRE_SHARED_DATA(ClipDir()); }

  int Compare(const std::string& args, std::string* out) const {
    return test::RunShell(
        test::StereovoBinary() + " compare --sequence " + ClipDir() + " --last 19 " + args, out);
  }

  test::TempDir dir_;
};

TEST_F(CompareCommandTest, EurocClipWithTimedGroundTruth) {
  std::string out;
  const std::string cmp = dir_ / "cmp";
  ASSERT_EQ(Compare("--frame body --gt " + ClipDir() + "/groundtruth_body.tum --out " + cmp, &out),
            0)
      << out;
  const nlohmann::ordered_json report = test::ReadJsonFile(cmp + "/compare.json");
  ASSERT_EQ(report["runs"].size(), 3u) << report.dump(2);
  const std::vector<std::string> variants = {"pnp", "ba", "ba_refine"};
  for (size_t i = 0; i < variants.size(); ++i) {
    const nlohmann::ordered_json& run = report["runs"][i];
    EXPECT_EQ(run["variant"], variants[i]);
    EXPECT_EQ(ReadKittiPoses(cmp + "/" + variants[i] + ".txt").size(), 20u) << variants[i];
    // Every frame has a ground-truth time within 0.01 s (the TUM file is at 200 Hz).
    EXPECT_EQ(run["frames"], 20) << run.dump(2);
    // At rest: the ground truth moves about 2 mm, the estimate under 1 cm.
    EXPECT_LT(run["ate_rmse_m"].get<double>(), 0.01) << run.dump(2);
  }
  EXPECT_EQ(report["sequence"], ClipDir());
}

// Poses of the body compared with a ground truth of the body need the body frame, which a
// KITTI folder does not have; a ground truth without times must cover the frames run.
TEST_F(CompareCommandTest, BadGroundTruthOrFrameIsBadInput) {
  std::string out;
  const std::string short_gt = dir_ / "short.txt";
  WriteKittiPoses(short_gt, std::vector<Pose>(5, Pose::Identity()));
  EXPECT_EQ(Compare("--gt " + short_gt + " --out " + (dir_ / "a"), &out), 2) << out;
  EXPECT_NE(out.find(short_gt + ": has 5 poses, the run needs 20"), std::string::npos) << out;
  const std::string kitti = test::SharedDataDir() + "/kitti/sequences/06";
  STEREOVO_REQUIRE_SHARED_DATA(kitti);
  EXPECT_EQ(test::RunShell(test::StereovoBinary() + " compare --sequence " + kitti +
                               " --frame body --gt " + short_gt + " --out " + (dir_ / "b"),
                           &out),
            2)
      << out;
  EXPECT_NE(out.find("--frame body"), std::string::npos) << out;
}

}  // namespace
}  // namespace stereovo
