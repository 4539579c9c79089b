#include "core/io/kitti_raw_layout.h"

#include <cstdint>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/kitti_raw_calib.h"
#include "core/io/sequence_layout.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

std::string DayDir() { return test::SharedDataDir() + "/kitti-raw/2011_09_26"; }
std::string DriveDir() { return DayDir() + "/2011_09_26_drive_0001_sync"; }

TEST(KittiDateTime, ParsesTheDrivesStrings) {
  int64_t ns = 0;
  // 2011-09-26 13:02:25 is 1317042145 s after 1970-01-01 00:00 (no time zone applied).
  ASSERT_TRUE(ParseKittiDateTime("2011-09-26 13:02:25.967790592", &ns));
  EXPECT_EQ(ns, 1317042145967790592LL);
  ASSERT_TRUE(ParseKittiDateTime("1970-01-01 00:00:00", &ns));
  EXPECT_EQ(ns, 0);
  ASSERT_TRUE(ParseKittiDateTime("2000-03-01 00:00:01.5  ", &ns));  // a leap year's March
  EXPECT_EQ(ns, 951868801500000000LL);
  for (const char* bad :
       {"", "2011-09-26", "2011-09-26 13:02", "2011-13-26 13:02:25.1", "2011-09-26 13:02:25.",
        "2011-09-26 13:02:25.1234567890", "2011-09-26T13:02:25.1", "2011-09-26 13:02:25.1 x"}) {
    EXPECT_FALSE(ParseKittiDateTime(bad, &ns)) << bad;
  }
}

// The day's calibration as the rig of cameras 00 and 01, and the rectified camera that
// P_rect_00 / P_rect_01 state (values of calib_cam_to_cam.txt).
TEST(KittiRawCalib, ReadsTheDaysCalibration) {
  const std::string calib = DayDir() + "/calib_cam_to_cam.txt";
  STEREOVO_REQUIRE_SHARED_DATA(calib);
  const StereoRig rig = LoadKittiRawCalib(calib);
  EXPECT_EQ(rig.cam0.width, 1392);
  EXPECT_EQ(rig.cam0.height, 512);
  EXPECT_DOUBLE_EQ(rig.cam0.fx, 9.842439e+02);
  EXPECT_DOUBLE_EQ(rig.cam1.cy, 2.455590e+02);
  ASSERT_EQ(rig.cam1.coefficients.size(), 5u);
  EXPECT_DOUBLE_EQ(rig.cam1.coefficients[4], -5.314062e-02);
  EXPECT_EQ(rig.cam0.distortion, DistortionModel::kRadtan);
  // x_01 = R_01 x_00 + T_01 with T_01 = (-0.537, ...): camera 01 sits 0.537 m to the right.
  EXPECT_NEAR(rig.T_cam0_cam1.translation().norm(), 0.5372, 1e-3);
  EXPECT_GT(rig.T_cam0_cam1.translation().x(), 0.53);
  ASSERT_TRUE(rig.rectification.has_value());
  EXPECT_EQ(rig.rectification->width, 1242);
  EXPECT_EQ(rig.rectification->height, 375);
  const StereoCamera cam = PublishedCamera(*rig.rectification, calib);
  EXPECT_DOUBLE_EQ(cam.fx, 7.215377e+02);
  EXPECT_DOUBLE_EQ(cam.cx, 6.095593e+02);
  EXPECT_DOUBLE_EQ(cam.cy, 1.728540e+02);
  EXPECT_NEAR(cam.baseline, 3.875744e+02 / 7.215377e+02, 1e-12);
  EXPECT_EQ(cam.right_cx_offset, 0.0);
  EXPECT_EQ(cam.width, 1242);

  // Colour cameras 02 and 03: their P_rect have their own offsets from camera 00.
  const StereoCamera color = PublishedCamera(*LoadKittiRawCalib(calib, 2, 3).rectification, calib);
  EXPECT_NEAR(color.baseline, (4.485728e+01 + 3.395242e+02) / 7.215377e+02, 1e-9);
}

TEST(KittiRawCalib, MalformedEntriesNameFileAndLine) {
  const std::string calib = DayDir() + "/calib_cam_to_cam.txt";
  STEREOVO_REQUIRE_SHARED_DATA(calib);
  std::ifstream in(calib);
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(line);
  test::TempDir dir;
  const auto write_without = [&](const std::string& key, const std::string& replacement) {
    std::string text;
    for (const std::string& line : lines) {
      text += (line.rfind(key + ":", 0) == 0 ? replacement : line) + "\n";
    }
    test::WriteTextFile(dir / "calib.txt", text);
    return dir / "calib.txt";
  };
  const auto error_of = [](const std::string& path) {
    try {
      LoadKittiRawCalib(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(error_of(write_without("P_rect_01", "")).find("no P_rect_01 entry"), std::string::npos);
  const std::string bad = error_of(write_without("D_00", "D_00: 1 2 x 4 5"));
  EXPECT_NE(bad.find("calib.txt:5"), std::string::npos) << bad;
  EXPECT_NE(bad.find("D_00 must have 5 numbers"), std::string::npos) << bad;
  EXPECT_NE(error_of(dir / "missing.txt").find("missing.txt"), std::string::npos);
}

// The shared _sync drive: rectified already, 108 pairs, its timestamps in nanoseconds.
TEST(KittiRawLayout, OpensTheRectifiedDrive) {
  STEREOVO_REQUIRE_SHARED_DATA(DriveDir());
  EXPECT_TRUE(IsKittiRawLayout(DriveDir()));
  const StereoSequence seq = OpenSequence(DriveDir(), SequenceLayout::kAuto);
  EXPECT_EQ(seq.layout(), "kitti_raw");
  EXPECT_EQ(seq.size(), 108u);
  EXPECT_FALSE(seq.rectified_on_load());
  EXPECT_TRUE(seq.has_times_file());
  EXPECT_TRUE(seq.warnings().empty());
  ASSERT_EQ(seq.timestamps_ns().size(), 108u);
  EXPECT_EQ(seq.timestamps_ns()[0], 1317042145967790592LL);
  EXPECT_NEAR(seq.timestamps()[1] - seq.timestamps()[0], 0.10313, 1e-5);
  EXPECT_EQ(seq.camera().width, 1242);
  EXPECT_NEAR(seq.camera().baseline, 0.53715, 1e-5);
  const StereoFrame frame = seq.Read(107);
  EXPECT_EQ(frame.left.cols, 1242);
  EXPECT_EQ(frame.right.rows, 375);
}

// A drive made here: three left images, the right camera missed the second; and the errors a
// broken drive gives.
class SmallDriveTest : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(DayDir() + "/calib_cam_to_cam.txt");
    fs::create_symlink(DayDir() + "/calib_cam_to_cam.txt", day_ / "calib_cam_to_cam.txt");
    const cv::Mat image(375, 1242, CV_8U, cv::Scalar(90));
    const std::vector<std::string> left_times = {"2011-09-26 13:02:25.000000000",
                                                 "2011-09-26 13:02:25.100000000",
                                                 "2011-09-26 13:02:25.200000000"};
    const std::vector<std::string> right_times = {"2011-09-26 13:02:25.000001000",
                                                  "2011-09-26 13:02:25.200002000"};
    WriteCamera("image_00", left_times, image);
    WriteCamera("image_01", right_times, image);
  }
  void WriteCamera(const std::string& name, const std::vector<std::string>& times,
                   const cv::Mat& image) {
    const fs::path camera = fs::path(drive_) / name;
    fs::create_directories(camera / "data");
    std::string text;
    for (size_t i = 0; i < times.size(); ++i) {
      char file[32];
      std::snprintf(file, sizeof(file), "%010zu.png", i);
      ASSERT_TRUE(cv::imwrite((camera / "data" / file).string(), image));
      text += times[i] + "\n";
    }
    test::WriteTextFile((camera / "timestamps.txt").string(), text);
  }
  std::string ErrorOf() {
    try {
      OpenSequence(drive_, SequenceLayout::kAuto);
    } catch (const InputError& e) {
      return e.what();
    }
    return "no error";
  }
  test::TempDir dir_;
  fs::path day_ = fs::path(dir_ / "2011_09_26");
  std::string drive_ = (day_ / "2011_09_26_drive_0099_sync").string();
  bool made_ = fs::create_directories(drive_);
};

TEST_F(SmallDriveTest, PairsByTimeAndSaysWhatItSkipped) {
  const StereoSequence seq = OpenSequence(drive_, SequenceLayout::kAuto);
  ASSERT_EQ(seq.size(), 2u);
  EXPECT_NE(seq.left_path(1).find("0000000002.png"), std::string::npos);
  EXPECT_NE(seq.right_path(1).find("0000000001.png"), std::string::npos);
  ASSERT_EQ(seq.warnings().size(), 1u);
  EXPECT_NE(seq.warnings()[0].find("image_00/data/0000000001.png"), std::string::npos)
      << seq.warnings()[0];
  EXPECT_NE(seq.warnings()[0].find("skipped"), std::string::npos);
}

// The colour pair alone (image_02/, image_03/): read as the colour cameras, its poses written
// as the rectified camera 00's (the offset P_rect_02 states undone).
TEST_F(SmallDriveTest, ColourPairOfCameras02And03) {
  fs::rename(fs::path(drive_) / "image_00", fs::path(drive_) / "image_02");
  fs::rename(fs::path(drive_) / "image_01", fs::path(drive_) / "image_03");
  EXPECT_TRUE(IsKittiRawColorOnly(drive_));
  const StereoSequence seq = OpenSequence(drive_, SequenceLayout::kAuto);
  EXPECT_EQ(seq.layout(), "kitti_raw_color");
  EXPECT_EQ(seq.size(), 2u);
  EXPECT_NEAR(seq.camera().baseline, (4.485728e+01 + 3.395242e+02) / 7.215377e+02, 1e-9);
  // P_rect_02 = K [I | t], t = K^-1 (44.85728, 0.2163791, 0.002745884).
  const Eigen::Vector3d t = seq.T_cam0_rect().translation();
  EXPECT_NEAR(t.x(), -0.0598492648, 1e-9);
  EXPECT_NEAR(t.y(), 0.0003579272, 1e-9);
  EXPECT_NEAR(t.z(), -0.002745884, 1e-12);
  // A motion of the colour camera, re-expressed for camera 00: the same rotation, and the lever
  // arm's share in the translation.
  Pose T = Pose::Identity();
  T.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const Pose out = seq.OutputPose(T, false);
  EXPECT_TRUE(out.linear().isApprox(T.linear(), 1e-12));
  EXPECT_TRUE(out.translation().isApprox(t - T.linear() * t, 1e-12));
}

TEST_F(SmallDriveTest, BrokenDrivesNameTheFile) {
  const std::string right_times = drive_ + "/image_01/timestamps.txt";
  test::WriteTextFile(right_times, "2011-09-26 13:02:25.0\n");
  EXPECT_NE(ErrorOf().find("image_01/timestamps.txt: has 1 timestamps for 2 images"),
            std::string::npos)
      << ErrorOf();
  test::WriteTextFile(right_times, "2011-09-26 13:02:25.0\nlater\n");
  EXPECT_NE(ErrorOf().find("image_01/timestamps.txt:2: not a date-time"), std::string::npos)
      << ErrorOf();
  fs::remove(right_times);
  EXPECT_NE(ErrorOf().find("timestamps file is missing"), std::string::npos) << ErrorOf();
  fs::remove_all(drive_ + "/image_01");
  EXPECT_NE(ErrorOf().find("image_01/data"), std::string::npos) << ErrorOf();
  WriteCamera("image_01", {"2011-09-26 13:02:25.0", "2011-09-26 13:02:25.2"},
              cv::Mat(100, 200, CV_8U, cv::Scalar(1)));
  EXPECT_NE(ErrorOf().find("image_01"), std::string::npos) << ErrorOf();  // size differs
  fs::remove(day_ / "calib_cam_to_cam.txt");
  EXPECT_NE(ErrorOf().find("calib_cam_to_cam.txt: calibration file is missing"), std::string::npos)
      << ErrorOf();
}

}  // namespace
}  // namespace stereovo
