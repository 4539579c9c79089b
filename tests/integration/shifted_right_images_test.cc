// The disparity-offset estimate on real images whose right camera is moved by a known amount:
// the shared KITTI clips with every right image shifted along its rows by a sub-pixel amount
// (Lanczos-4 resampling), which makes every disparity that much smaller. The estimate has to
// follow the shift, and ba's trajectory has to stay about as good as on the clip as recorded.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

struct ClipRun {
  double ate_m = 0.0;
  double offset_px = 0.0;
  double sigma_px = 0.0;
};

// A copy of `clip` in `dir`: image_0 and calib.txt linked, image_1 shifted right by `shift_px`.
void MakeShiftedClip(const fs::path& clip, const fs::path& dir, double shift_px) {
  fs::create_directories(dir / "image_1");
  fs::create_directory_symlink(clip / "image_0", dir / "image_0");
  fs::create_symlink(clip / "calib.txt", dir / "calib.txt");
  const cv::Mat shift = (cv::Mat_<double>(2, 3) << 1.0, 0.0, shift_px, 0.0, 1.0, 0.0);
  for (const auto& entry : fs::directory_iterator(clip / "image_1")) {
    const cv::Mat image = cv::imread(entry.path().string(), cv::IMREAD_UNCHANGED);
    ASSERT_FALSE(image.empty()) << entry.path();
    cv::Mat shifted;
    cv::warpAffine(image, shifted, shift, image.size(), cv::INTER_LANCZOS4, cv::BORDER_REPLICATE);
    ASSERT_TRUE(cv::imwrite((dir / "image_1" / entry.path().filename()).string(), shifted));
  }
}

ClipRun RunBa(const std::string& sequence, const std::string& gt, const test::TempDir& dir,
              const std::string& name) {
  const std::string out = dir / (name + ".txt");
  const std::string report = dir / (name + ".json");
  std::string log;
  const int status = test::RunShell(test::StereovoBinary() + " run --quiet --mode ba --sequence " +
                                        sequence + " --output " + out + " --report " + report,
                                    &log);
  EXPECT_EQ(status, 0) << log;
  ClipRun run;
  std::ifstream in(report);
  const nlohmann::json j = nlohmann::json::parse(in, nullptr, false);
  EXPECT_FALSE(j.is_discarded()) << report;
  if (j.is_discarded()) return run;
  run.offset_px = j["backend"].value("disparity_offset_px", 0.0);
  run.sigma_px = j["backend"].value("disparity_offset_sigma_px", 0.0);
  run.ate_m =
      EvaluateTrajectory(ReadKittiPoses(gt), ReadKittiPoses(out), EvaluationOptions{}).ate.rmse_m;
  return run;
}

class ShiftedRightImagesTest : public ::testing::TestWithParam<const char*> {};

TEST_P(ShiftedRightImagesTest, TheOffsetEstimateFollowsAndBaHolds) {
  const std::string name = GetParam();
  const std::string clip = test::SharedDataDir() + "/kitti/sequences/" + name;
  const std::string gt = test::SharedDataDir() + "/kitti/poses/" + name + ".txt";
  STEREOVO_REQUIRE_SHARED_DATA(clip);
  test::TempDir dir;
  constexpr double kShiftPx = 0.5;
  MakeShiftedClip(clip, dir / "shifted", kShiftPx);
  const ClipRun recorded = RunBa(clip, gt, dir, "recorded");
  const ClipRun shifted = RunBa(dir / "shifted", gt, dir, "shifted");
  std::printf("%s: offset %+.3f -> %+.3f px (shift %.2f px), ATE %.3f -> %.3f m\n", name.c_str(),
              recorded.offset_px, shifted.offset_px, kShiftPx, recorded.ate_m, shifted.ate_m);
  // Disparities kShiftPx smaller: the offset (measured minus true disparity) kShiftPx lower.
  EXPECT_NEAR(shifted.offset_px - recorded.offset_px, -kShiftPx, 0.15)
      << "recorded " << recorded.offset_px << " shifted " << shifted.offset_px;
  EXPECT_LE(shifted.ate_m, 1.3 * recorded.ate_m)
      << "recorded " << recorded.ate_m << " shifted " << shifted.ate_m;
}

INSTANTIATE_TEST_SUITE_P(KittiClips, ShiftedRightImagesTest, ::testing::Values("06", "01"));

}  // namespace
}  // namespace stereovo
