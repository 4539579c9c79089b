// KITTI raw drives as downloaded: the shared rectified drive (2011_09_26_drive_0001_sync) runs
// with no flag but --sequence, and an unrectified copy of it (made here by undoing KITTI's
// rectification with the day's K, D, R_rect, P_rect) is rectified on load into the same geometry:
// the same rows, the same disparity offset and the same trajectory.
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/config/text_parsing.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/kitti_raw_calib.h"
#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

std::string DayDir() { return test::SharedDataDir() + "/kitti-raw/2011_09_26"; }
std::string DriveDir() { return DayDir() + "/2011_09_26_drive_0001_sync"; }

cv::Mat ToCv(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  }
  return out;
}

// For every pixel of a raw camera image, where it lies in the rectified image (the inverse of
// what rectification on load does), as cv::remap maps.
void RawFromRectifiedMaps(const CameraCalibration& raw, const Eigen::Matrix3d& R_rect,
                          const Eigen::Matrix<double, 3, 4>& P_rect, cv::Mat* map_x,
                          cv::Mat* map_y) {
  std::vector<cv::Point2d> pixels;
  pixels.reserve(static_cast<size_t>(raw.width) * raw.height);
  for (int v = 0; v < raw.height; ++v) {
    for (int u = 0; u < raw.width; ++u) pixels.emplace_back(u, v);
  }
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << raw.fx, 0.0, raw.cx, 0.0, raw.fy, raw.cy, 0.0, 0.0, 1.0);
  const cv::Mat D(raw.coefficients, true);
  std::vector<cv::Point2d> rectified;
  cv::undistortPoints(pixels, rectified, K, D.reshape(1, 1), ToCv(R_rect), ToCv(P_rect),
                      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 50, 1e-9));
  map_x->create(raw.height, raw.width, CV_32F);
  map_y->create(raw.height, raw.width, CV_32F);
  for (int v = 0; v < raw.height; ++v) {
    for (int u = 0; u < raw.width; ++u) {
      const cv::Point2d& p = rectified[static_cast<size_t>(v) * raw.width + u];
      map_x->at<float>(v, u) = static_cast<float>(p.x);
      map_y->at<float>(v, u) = static_cast<float>(p.y);
    }
  }
}

// An unrectified copy of the shared drive's first `frames` pairs in `day`/NAME_extract, with the
// day's calibration beside it; returns the drive folder.
std::string MakeUnrectifiedDrive(const fs::path& day, int frames) {
  fs::create_directories(day);
  fs::create_symlink(DayDir() + "/calib_cam_to_cam.txt", day / "calib_cam_to_cam.txt");
  const fs::path drive = day / "2011_09_26_drive_0001_extract";
  const StereoRig rig = LoadKittiRawCalib(DayDir() + "/calib_cam_to_cam.txt");
  const PublishedRectification& rect = *rig.rectification;
  for (int side = 0; side < 2; ++side) {
    const std::string camera = side == 0 ? "image_00" : "image_01";
    cv::Mat map_x, map_y;
    RawFromRectifiedMaps(side == 0 ? rig.cam0 : rig.cam1, side == 0 ? rect.R_left : rect.R_right,
                         side == 0 ? rect.P_left : rect.P_right, &map_x, &map_y);
    fs::create_directories(drive / camera / "data");
    for (int i = 0; i < frames; ++i) {
      char name[32];
      std::snprintf(name, sizeof(name), "%010d.png", i);
      const cv::Mat rectified = cv::imread((fs::path(DriveDir()) / camera / "data" / name).string(),
                                           cv::IMREAD_GRAYSCALE);
      EXPECT_FALSE(rectified.empty()) << name;
      cv::Mat raw;
      cv::remap(rectified, raw, map_x, map_y, cv::INTER_CUBIC, cv::BORDER_CONSTANT);
      EXPECT_TRUE(cv::imwrite((drive / camera / "data" / name).string(), raw));
    }
    const std::vector<std::string> times = ReadLines(DriveDir() + "/" + camera + "/timestamps.txt");
    std::string text;
    for (int i = 0; i < frames; ++i) text += times[static_cast<size_t>(i)] + "\n";
    test::WriteTextFile((drive / camera / "timestamps.txt").string(), text);
  }
  return drive.string();
}

nlohmann::ordered_json RunStereovo(const std::string& args, const test::TempDir& dir,
                                   const std::string& name) {
  std::string log;
  const std::string report = dir / (name + ".json");
  EXPECT_EQ(
      test::RunShell(test::StereovoBinary() + " run --quiet " + args + " --report " + report, &log),
      0)
      << log;
  return test::ReadJsonFile(report);
}

class KittiRawTest : public ::testing::Test {
 protected:
  void SetUp() override { STEREOVO_REQUIRE_SHARED_DATA(DriveDir()); }
};

// With no flag but --sequence: every frame posed, the TUM file carries the drive's timestamps.
TEST_F(KittiRawTest, RectifiedDriveRunsWithNoOtherFlag) {
  test::TempDir dir;
  for (const char* mode : {"pnp", "ba"}) {
    const std::string out = dir / (std::string(mode) + ".tum");
    const nlohmann::ordered_json r = RunStereovo(
        "--sequence " + DriveDir() + " --mode " + mode + " --format tum --output " + out, dir,
        mode);
    EXPECT_EQ(r["layout"], "kitti_raw");
    EXPECT_EQ(r["frames"], 108);
    EXPECT_EQ(r["lost_frames"], 0);
    const Trajectory t = ReadTumTrajectory(out);
    ASSERT_EQ(t.poses.size(), 108u) << mode;
    ASSERT_EQ(t.timestamps_ns.size(), 108u);
    EXPECT_EQ(t.timestamps_ns.front(), 1317042145967790592LL);  // 2011-09-26 13:02:25.967790592
    // The drive moves about 0.4-0.5 m a frame along the street.
    EXPECT_GT(t.poses.back().translation().norm(), 30.0) << mode;
  }
}

// Rectified on load into KITTI's published geometry, the unrectified copy gives the rectified
// drive's rows, disparity offset and trajectory (measured on 100 frames: docs/measurements.md,
// "KITTI raw drives").
TEST_F(KittiRawTest, UnrectifiedDriveMatchesTheRectifiedOne) {
  constexpr int kFrames = 30;
  test::TempDir dir;
  const std::string raw = MakeUnrectifiedDrive(fs::path(dir / "2011_09_26"), kFrames);
  const std::string last = " --last " + std::to_string(kFrames - 1);
  const nlohmann::ordered_json rectified =
      RunStereovo("--sequence " + DriveDir() + last + " --output " + dir / "rect.txt", dir, "rect");
  const nlohmann::ordered_json unrectified =
      RunStereovo("--sequence " + raw + " --output " + dir / "raw.txt", dir, "raw");
  EXPECT_EQ(unrectified["frames"], kFrames);
  EXPECT_TRUE(unrectified["rectification"]["rectified_on_load"].get<bool>())
      << unrectified["rectification"].dump();
  const std::vector<Pose> a = ReadKittiPoses(dir / "rect.txt");
  const std::vector<Pose> b = ReadKittiPoses(dir / "raw.txt");
  const double ate = EvaluateTrajectory(a, b, EvaluationOptions{}).ate.rmse_m;
  EXPECT_LE(ate, 0.05);

  std::string log;
  const auto check = [&](const std::string& sequence, const std::string& name) {
    EXPECT_EQ(test::RunShell(test::StereovoBinary() + " calib-check --quiet --sequence " +
                                 sequence + " --json " + dir / name,
                             &log),
              0)
        << log;
    return test::ReadJsonFile(dir / name);
  };
  const nlohmann::ordered_json c_rect = check(DriveDir() + last, "rect_check.json");
  const nlohmann::ordered_json c_raw = check(raw, "raw_check.json");
  // KITTI's own rectification leaves the drive's rows 0.30 px apart (median); rectifying on load
  // adds nothing to that.
  EXPECT_NEAR(c_raw["row_offset_median_px"].get<double>(),
              c_rect["row_offset_median_px"].get<double>(), 0.05);
  EXPECT_LE(c_raw["row_offset_median_abs_px"].get<double>(),
            c_rect["row_offset_median_abs_px"].get<double>() + 0.05);
  EXPECT_NEAR(c_raw["disparity_offset_px"].get<double>(),
              c_rect["disparity_offset_px"].get<double>(), 0.2);
  // The verdicts name the numbers of the day's calib_cam_to_cam.txt: P_rect_01 for the rectified
  // drive, K_01 / R_01 for the raw one.
  const std::string v_rect = c_rect["verdict"], v_raw = c_raw["verdict"];
  EXPECT_NE(v_rect.find("calib_cam_to_cam.txt P_rect_01"), std::string::npos) << v_rect;
  EXPECT_NE(v_raw.find("calib_cam_to_cam.txt K_01"), std::string::npos) << v_raw;
  EXPECT_EQ(v_raw.find("calib.txt"), std::string::npos) << v_raw;
  std::printf(
      "ATE between them %.4f m; rows median %+.3f / %+.3f px, median |dy| %.3f / %.3f px; "
      "offset %+.3f / %+.3f px\n",
      ate, c_rect["row_offset_median_px"].get<double>(),
      c_raw["row_offset_median_px"].get<double>(), c_rect["row_offset_median_abs_px"].get<double>(),
      c_raw["row_offset_median_abs_px"].get<double>(), c_rect["disparity_offset_px"].get<double>(),
      c_raw["disparity_offset_px"].get<double>());
  std::printf("verdicts:\n  %s\n  %s\n", v_rect.c_str(), v_raw.c_str());
}

}  // namespace
}  // namespace stereovo
