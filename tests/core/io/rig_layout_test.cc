// ReadKalibrCamchain and OpenRigSequence: a user's raw rig with a Kalibr calibration.
#include "core/io/rig_layout.h"

#include <filesystem>
#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/io/euroc_layout.h"
#include "core/io/sequence_layout.h"
#include "core/util/error.h"
#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

// EuRoC V1's calibration as Kalibr writes it (kalibr_calibrate_cameras, camchain.yaml).
const char* kCamchain = R"(cam0:
  T_cam_imu:
  - [0.0148655429818, 0.999557249008, -0.0257744366974, 0.065222909535]
  - [-0.999880929698, 0.0149672133247, 0.00375618835797, -0.0207064330097]
  - [0.00414029679422, 0.025715529948, 0.999660727178, -0.00805464115599]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [-0.28340811, 0.07395907, 0.00019359, 1.76187114e-05]
  distortion_model: radtan
  intrinsics: [458.654, 457.296, 367.215, 248.375]
  resolution: [752, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cam_imu:
  - [0.0125552670891, 0.999598781151, -0.0253898008918, -0.0436149451061]
  - [-0.999755099723, 0.0130119051815, 0.0179005838253, -0.0196249081011]
  - [0.0182237714554, 0.0251588363115, 0.999517347078, -0.00663534813545]
  - [0.0, 0.0, 0.0, 1.0]
  T_cn_cnm1:
  - [0.999997256477881, 0.002312067192424, 0.000376008102415, -0.110073808127187]
  - [-0.002317135723281, 0.999898048506644, 0.014089835846648, 0.000399121547014]
  - [-0.000343393120525, -0.014090668452714, 0.999900662637729, -0.000853702503357]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: pinhole
  distortion_coeffs: [-0.28368365, 0.07451284, -0.00010473, -3.55590700e-05]
  distortion_model: radtan
  intrinsics: [457.587, 456.134, 379.999, 255.238]
  resolution: [752, 480]
  rostopic: /cam1/image_raw
)";

std::string Error(const std::string& path) {
  try {
    ReadKalibrCamchain(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(KalibrCamchain, ReadsEurocsCalibrationLikeItsSensorFiles) {
  test::TempDir dir;
  test::WriteFileBytes(dir / "camchain.yaml", kCamchain);
  const StereoRig rig = ReadKalibrCamchain(dir / "camchain.yaml");
  EXPECT_EQ(rig.cam0.distortion, DistortionModel::kRadtan);
  EXPECT_EQ(rig.cam1.coefficients.size(), 4u);
  EXPECT_DOUBLE_EQ(rig.cam1.cx, 379.999);
  EXPECT_EQ(rig.cam0.width, 752);
  // T_cn_cnm1 maps cam0 into cam1: cam1 sits 11 cm along cam0's x axis.
  EXPECT_NEAR(rig.T_cam0_cam1.translation().x(), 0.110, 0.001);
  ASSERT_TRUE(rig.T_body_cam0.has_value());
  // The same rig as EuRoC's two sensor.yaml files give, where the shared clip is available.
  const std::string sensor0 = test::SharedDataDir() + "/euroc/V1_01_micro/mav0/cam0/sensor.yaml";
  const std::string sensor1 = test::SharedDataDir() + "/euroc/V1_01_micro/mav0/cam1/sensor.yaml";
  STEREOVO_REQUIRE_SHARED_DATA(sensor1);
  Pose T_b_c0, T_b_c1;
  ReadEurocSensorYaml(sensor0, &T_b_c0);
  ReadEurocSensorYaml(sensor1, &T_b_c1);
  const Pose euroc = T_b_c0.inverse() * T_b_c1;
  EXPECT_LT((euroc.translation() - rig.T_cam0_cam1.translation()).norm(), 1e-6);
  EXPECT_LT(RotationAngle(euroc.linear().transpose() * rig.T_cam0_cam1.linear()), 1e-6);
  EXPECT_LT((T_b_c0.translation() - rig.T_body_cam0->translation()).norm(), 1e-6);
}

TEST(KalibrCamchain, NamesTheBadKey) {
  test::TempDir dir;
  const std::string path = dir / "camchain.yaml";
  auto with = [&](const std::string& from, const std::string& to) {
    std::string text = kCamchain;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    test::WriteFileBytes(path, text);
    return Error(path);
  };
  EXPECT_NE(with("distortion_model: radtan\n  intrinsics: [457",
                 "distortion_model: fov\n  intrinsics: [457")
                .find("cam1.distortion_model': unknown model 'fov'"),
            std::string::npos);
  EXPECT_NE(with("camera_model: pinhole\n  distortion_coeffs: [-0.28340811",
                 "camera_model: omni\n  distortion_coeffs: [-0.28340811")
                .find("cam0.camera_model"),
            std::string::npos);
  EXPECT_NE(with("  T_cn_cnm1:\n", "  T_other:\n").find("cam1.T_cn_cnm1': missing"),
            std::string::npos);
  EXPECT_NE(
      with("resolution: [752, 480]\n  rostopic: /cam1", "resolution: [640, 480]\n  rostopic: /cam1")
          .find("resolutions differ"),
      std::string::npos);
  EXPECT_NE(with("cam1:\n", "camX:\n").find("'cam1': missing"), std::string::npos);
  EXPECT_NE(
      with("[0.0, 0.0, 0.0, 1.0]\n  cam_overlaps: [0]", "[0.0, 0.0, 0.0, 2.0]\n  cam_overlaps: [0]")
          .find("0 0 0 1"),
      std::string::npos);
}

TEST(RigLayout, OpensLeftAndRightFoldersWithTheCamchain) {
  test::TempDir dir;
  const std::string seq = dir / "rig";
  fs::create_directories(seq + "/left");
  fs::create_directories(seq + "/right");
  test::WriteFileBytes(seq + "/camchain.yaml", kCamchain);
  cv::Mat image(480, 752, CV_8UC1);
  cv::setRNGSeed(5);
  for (const char* name : {"a_000.png", "a_001.png"}) {
    cv::randu(image, 0, 256);
    ASSERT_TRUE(cv::imwrite(seq + "/left/" + name, image));
    ASSERT_TRUE(cv::imwrite(seq + "/right/" + name, image));
  }
  const StereoSequence s = OpenSequence(seq, SequenceLayout::kAuto);
  EXPECT_EQ(s.layout(), "rig");
  EXPECT_EQ(s.size(), 2u);
  EXPECT_FALSE(s.has_times_file());
  EXPECT_TRUE(s.rectified_on_load());
  EXPECT_NEAR(s.camera().baseline, 0.110, 0.001);
  test::WriteFileBytes(seq + "/times.txt", "0.0\n0.05\n");
  EXPECT_DOUBLE_EQ(OpenSequence(seq, SequenceLayout::kRig).timestamps()[1], 0.05);
  test::WriteFileBytes(seq + "/times.txt", "0.0\n");
  try {
    OpenSequence(seq, SequenceLayout::kRig);
    ADD_FAILURE() << "a short times.txt was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("times.txt"), std::string::npos) << e.what();
  }
  // Another camchain by --rig; a camchain given for another layout is an error.
  fs::rename(seq + "/camchain.yaml", dir / "elsewhere.yaml");
  fs::remove(seq + "/times.txt");
  EXPECT_EQ(OpenSequence(seq, SequenceLayout::kAuto, dir / "elsewhere.yaml").size(), 2u);
  EXPECT_THROW(OpenSequence(seq, SequenceLayout::kKitti, dir / "elsewhere.yaml"), InputError);
  try {
    OpenSequence(seq, SequenceLayout::kRig);
    ADD_FAILURE() << "a rig without a camchain was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("camchain.yaml"), std::string::npos) << e.what();
  }
}

TEST(SequenceLayout, AnUnknownFolderIsNamed) {
  test::TempDir dir;
  fs::create_directories(dir / "nothing");
  try {
    OpenSequence(dir / "nothing", SequenceLayout::kAuto);
    ADD_FAILURE() << "an empty folder was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a sequence folder"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereovo
