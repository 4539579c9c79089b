// `stereovo run` on a JPEG copy (quality 95) of the shared KITTI clip: the trajectories of pnp
// and ba stay within 5 cm ATE of those of the PNG original.
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clip_util.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::vector<Pose> RunOdometry(const std::string& sequence, const std::string& mode,
                              const std::string& output) {
  std::string log;
  const int status = test::RunShell(test::StereovoBinary() + " run --quiet --sequence " + sequence +
                                        " --output " + output + " --mode " + mode,
                                    &log);
  EXPECT_EQ(status, 0) << log;
  return ReadKittiPoses(output);
}

TEST(JpegSequence, TrajectoriesWithinFiveCentimetresOfThePngRun) {
  STEREOVO_REQUIRE_SHARED_DATA(test::ClipDir());
  test::TempDir dir;
  const std::string jpeg_seq = dir / "jpeg";
  test::MakeJpegSequence(jpeg_seq, test::Range(0, 51), 95);
  for (const std::string mode : {"pnp", "ba"}) {
    const std::vector<Pose> png = RunOdometry(test::ClipDir(), mode, dir / (mode + "_png.txt"));
    const std::vector<Pose> jpeg = RunOdometry(jpeg_seq, mode, dir / (mode + "_jpeg.txt"));
    ASSERT_EQ(png.size(), 51u);
    ASSERT_EQ(jpeg.size(), png.size());
    const double ate = ComputeAte(png, jpeg).rmse_m;
    std::printf("JPEG (quality 95) vs PNG, %s: ATE %.4f m over %zu frames\n", mode.c_str(), ate,
                jpeg.size());
    EXPECT_LT(ate, 0.05) << mode;
  }
}

}  // namespace
}  // namespace stereovo
