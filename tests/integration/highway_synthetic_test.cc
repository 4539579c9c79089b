// The synthetic highway end to end: `stereovo synth --scene highway` renders a fast drive
// (25 m/s) past distant trees and hills, `stereovo run` tracks every frame, and the report's
// stereo section says what makes it a highway: most matches are far, with a median disparity of
// a few pixels (docs/measurements.md, "Synthetic highway").
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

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

// The highway (seed 21) along the first 100 frames of `gt_path` rendered into `dir`/hw with the
// synth flags `right_camera`.
void RenderFirst100(const std::string& gt_path, const std::string& right_camera,
                    const test::TempDir& dir) {
  std::vector<Pose> drive = ReadKittiPoses(gt_path);
  drive.resize(100);
  WriteKittiPoses(dir / "drive.txt", drive);
  std::string out;
  ASSERT_EQ(
      test::RunShell(test::StereovoBinary() + " synth --scene highway --seed 21 " + right_camera +
                         " --trajectory " + (dir / "drive.txt") + " --output " + (dir / "hw"),
                     &out),
      0)
      << out;
}

// A right camera exposed 2 ms after the left (`synth --right-time-offset-ms 2`) on the first 100
// frames of KITTI 01's highway replay: ba with backend.estimate_time_offset measures it and
// keeps its accuracy; without it the offset passes for a disparity offset and costs accuracy.
// Measured: estimate 2.07 +- 0.15 ms, ATE 0.37 m with the estimate and 1.15 m without (the exact
// render: 0.44 m); docs/measurements.md, "A left-right exposure time offset".
TEST(HighwaySynthetic, RightExposureTimeOffsetIsEstimated) {
  const std::string gt_path = test::SharedDataDir() + "/kitti-gt/01.txt";
  STEREOVO_REQUIRE_SHARED_DATA(gt_path);
  test::TempDir dir;
  const std::string bin = test::StereovoBinary();
  std::string out;
  ASSERT_NO_FATAL_FAILURE(RenderFirst100(gt_path, "--right-time-offset-ms 2", dir));
  test::WriteTextFile(dir / "timed.yaml", "%YAML:1.0\nbackend:\n  estimate_time_offset: true\n");
  const auto run = [&](const std::string& name, const std::string& args) {
    const std::string report = dir / (name + ".json");
    EXPECT_EQ(
        test::RunShell(bin + " run --quiet --mode ba --sequence " + (dir / "hw/sequences/00") +
                           " --output " + (dir / (name + ".txt")) + " --gt " +
                           (dir / "hw/poses/00.txt") + " --report " + report + args,
                       &out),
        0)
        << out;
    return test::ReadJsonFile(report);
  };
  const nlohmann::ordered_json plain = run("plain", "");
  const nlohmann::ordered_json timed = run("timed", " --config " + (dir / "timed.yaml"));
  EXPECT_FALSE(plain["backend"].contains("time_offset_ms"));
  ASSERT_TRUE(timed["backend"].contains("time_offset_ms")) << timed["backend"].dump(2);
  const double tau = timed["backend"]["time_offset_ms"].get<double>();
  EXPECT_NEAR(tau, 2.0, 0.4);
  EXPECT_GT(timed["backend"]["time_offset_sigma_ms"].get<double>(), 0.0);
  // The offset is not mistaken for a disparity offset.
  EXPECT_LT(std::abs(timed["backend"]["disparity_offset_px"].get<double>()), 0.15);
  const double ate_plain = plain["evaluation"]["ate_rmse_m"].get<double>();
  const double ate_timed = timed["evaluation"]["ate_rmse_m"].get<double>();
  EXPECT_LT(ate_timed, 0.6 * ate_plain) << "with " << ate_timed << " without " << ate_plain;
  std::printf("time offset %.3f +- %.3f ms; ATE %.3f m with, %.3f m without\n", tau,
              timed["backend"]["time_offset_sigma_ms"].get<double>(), ate_timed, ate_plain);
}

// The saddle the real KITTI rectifications read, rendered into a 100-frame highway
// (--right-field-px 0.85,0.7): the windows estimate it and the offset is not mistaken for it.
// Under calib-check's prior of 1.0 px they read 0.96 and 0.70 px on this drive; under run's
// default 0.2 px they are on their way there after 100 frames (0.53, 0.61; 0.79, 0.76 after 600).
TEST(HighwaySynthetic, RightFieldIsEstimated) {
  const std::string gt_path = test::SharedDataDir() + "/kitti-gt/01.txt";
  STEREOVO_REQUIRE_SHARED_DATA(gt_path);
  test::TempDir dir;
  const std::string bin = test::StereovoBinary();
  std::string out;
  ASSERT_NO_FATAL_FAILURE(RenderFirst100(gt_path, "--right-field-px 0.85,0.7", dir));
  test::WriteTextFile(dir / "field.yaml",
                      "%YAML:1.0\nbackend:\n  disparity_field_prior_sigma_px: 1.0\n");
  const std::string report = dir / "field.json";
  ASSERT_EQ(test::RunShell(bin + " run --quiet --mode ba --sequence " + (dir / "hw/sequences/00") +
                               " --output " + (dir / "field.txt") + " --report " + report +
                               " --config " + (dir / "field.yaml"),
                           &out),
            0)
      << out;
  const nlohmann::ordered_json backend = test::ReadJsonFile(report)["backend"];
  ASSERT_TRUE(backend.contains("disparity_field_rows_px")) << backend.dump(2);
  const double rows = backend["disparity_field_rows_px"].get<double>();
  const double columns = backend["disparity_field_columns_px"].get<double>();
  std::printf("field %.3f +- %.3f, %.3f +- %.3f px; offset %+.3f px\n", rows,
              backend["disparity_field_rows_sigma_px"].get<double>(), columns,
              backend["disparity_field_columns_sigma_px"].get<double>(),
              backend["disparity_offset_px"].get<double>());
  EXPECT_NEAR(rows, 0.85, 0.2);
  EXPECT_NEAR(columns, 0.7, 0.14);
  EXPECT_GT(backend["disparity_field_rows_sigma_px"].get<double>(), 0.0);
  EXPECT_LT(std::abs(backend["disparity_offset_px"].get<double>()), 0.15);
}

}  // namespace
}  // namespace stereovo
