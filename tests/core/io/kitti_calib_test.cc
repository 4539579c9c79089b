#include "core/io/kitti_calib.h"

#include <fstream>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

void WriteText(const std::string& path, const std::string& text) { std::ofstream(path) << text; }

const char* kKitti06Calib =
    "P0: 7.070912000000e+02 0.000000000000e+00 6.018873000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 7.070912000000e+02 1.831104000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n"
    "P1: 7.070912000000e+02 0.000000000000e+00 6.018873000000e+02 -3.798145000000e+02 "
    "0.000000000000e+00 7.070912000000e+02 1.831104000000e+02 0.000000000000e+00 "
    "0.000000000000e+00 0.000000000000e+00 1.000000000000e+00 0.000000000000e+00\n";

TEST(KittiCalib, ReadsLabeledKittiCalib) {
  test::TempDir dir;
  WriteText(dir / "calib.txt", kKitti06Calib);
  const StereoCamera cam = LoadKittiCalib(dir / "calib.txt");
  EXPECT_DOUBLE_EQ(cam.fx, 707.0912);
  EXPECT_DOUBLE_EQ(cam.fy, 707.0912);
  EXPECT_DOUBLE_EQ(cam.cx, 601.8873);
  EXPECT_DOUBLE_EQ(cam.cy, 183.1104);
  EXPECT_NEAR(cam.baseline, 379.8145 / 707.0912, 1e-12);
  EXPECT_EQ(cam.right_cx_offset, 0.0);
}

TEST(KittiCalib, ReadsTheRightPrincipalPointAsAnOffset) {
  // A right principal point corrected by 1.3 px (as calib-check suggests) takes effect.
  test::TempDir dir;
  WriteText(dir / "calib.txt",
            "P0: 700 0 600 0 0 700 180 0 0 0 1 0\nP1: 700 0 601.3 -350 0 700 180 0 0 0 1 0\n");
  const StereoCamera cam = LoadKittiCalib(dir / "calib.txt");
  EXPECT_DOUBLE_EQ(cam.cx, 600.0);
  EXPECT_NEAR(cam.right_cx_offset, 1.3, 1e-12);
  EXPECT_DOUBLE_EQ(cam.baseline, 0.5);
  // Half the focal length apart is no rectified pair.
  WriteText(dir / "far.txt",
            "P0: 700 0 600 0 0 700 180 0 0 0 1 0\nP1: 700 0 951 -350 0 700 180 0 0 0 1 0\n");
  try {
    LoadKittiCalib(dir / "far.txt");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("far.txt"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("P1[0][2]"), std::string::npos) << e.what();
  }
}

TEST(KittiCalib, ReadsUnlabeledCalib) {
  test::TempDir dir;
  WriteText(dir / "calib.txt",
            "700 0 600 0 0 700 180 0 0 0 1 0\n700 0 600 -350 0 700 180 0 0 0 1 0\n");
  const StereoCamera cam = LoadKittiCalib(dir / "calib.txt");
  EXPECT_DOUBLE_EQ(cam.baseline, 0.5);
}

TEST(KittiCalib, RejectsElevenNumbersWithLine) {
  test::TempDir dir;
  WriteText(dir / "calib.txt",
            "P0: 700 0 600 0 0 700 180 0 0 0 1 0\nP1: 700 0 600 -350 0 700 180 0 0 0 1\n");
  try {
    LoadKittiCalib(dir / "calib.txt");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("calib.txt:2"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("12 numbers"), std::string::npos) << e.what();
  }
}

TEST(KittiCalib, RejectsTextZeroFocalAndNoBaseline) {
  test::TempDir dir;
  WriteText(dir / "a.txt",
            "P0: 700 0 600 0 0 700 180 0 0 0 1 zero\nP1: 700 0 600 -350 0 700 180 0 0 0 1 0\n");
  EXPECT_THROW(LoadKittiCalib(dir / "a.txt"), InputError);
  WriteText(dir / "b.txt",
            "P0: 0 0 600 0 0 700 180 0 0 0 1 0\nP1: 700 0 600 -350 0 700 180 0 0 0 1 0\n");
  EXPECT_THROW(LoadKittiCalib(dir / "b.txt"), InputError);
  WriteText(dir / "c.txt",
            "P0: 700 0 600 0 0 700 180 0 0 0 1 0\nP1: 700 0 600 0 0 700 180 0 0 0 1 0\n");
  EXPECT_THROW(LoadKittiCalib(dir / "c.txt"), InputError);
  EXPECT_THROW(LoadKittiCalib(dir / "missing.txt"), InputError);
  WriteText(dir / "empty.txt", "");
  EXPECT_THROW(LoadKittiCalib(dir / "empty.txt"), InputError);
}

}  // namespace
}  // namespace stereovo
