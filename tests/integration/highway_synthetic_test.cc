// The synthetic highway end to end: `stereovo synth --scene highway` renders a fast drive
// (25 m/s) past distant trees and hills, `stereovo run` tracks every frame, and the report's
// stereo section says what makes it a highway: most matches are far, with a median disparity of
// a few pixels (docs/measurements.md, "Synthetic highway").
#include <string>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

TEST(HighwaySynthetic, FarFeaturesAndEveryFramePosed) {
  constexpr int kFrames = 10;
  test::TempDir dir;
  WriteKittiPoses(dir / "drive.txt", test::StraightDrive(kFrames, 2.5));
  const std::string bin = test::StereovoBinary();
  std::string out;
  ASSERT_EQ(test::RunShell(bin + " synth --scene highway --seed 2 --trajectory " +
                               (dir / "drive.txt") + " --output " + (dir / "hw"),
                           &out),
            0)
      << out;
  const std::string report = dir / "run.json";
  ASSERT_EQ(test::RunShell(bin + " run --quiet --sequence " + (dir / "hw/sequences/00") +
                               " --output " + (dir / "est.txt") + " --gt " +
                               (dir / "hw/poses/00.txt") + " --report " + report,
                           &out),
            0)
      << out;
  EXPECT_EQ(ReadKittiPoses(dir / "est.txt").size(), static_cast<size_t>(kFrames));
  const nlohmann::ordered_json r = test::ReadJsonFile(report);
  EXPECT_EQ(r["frames"], kFrames);
  EXPECT_EQ(r["lost_frames"], 0);
  const nlohmann::ordered_json& stereo = r["stereo"];
  EXPECT_EQ(stereo["frames"], kFrames);
  EXPECT_GT(stereo["matches_median"].get<double>(), 300.0);
  // Measured: p50 3.8 px (depth ~100 m), p90 26 px; the street's and KITTI 06's are 18 and 19 px.
  const double median = stereo["disparity_px"]["p50"].get<double>();
  EXPECT_GT(median, 1.0);
  EXPECT_LT(median, 12.0);
  // A loose bound (measured 0.10 m over the 22.5 m): the drive is tracked, not lost.
  EXPECT_LT(r["evaluation"]["ate_rmse_m"].get<double>(), 0.5);
}

}  // namespace
}  // namespace stereovo
