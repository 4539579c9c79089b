// OpenEurocSequence: the EuRoC/ASL layout (mav0/cam0, cam1: sensor.yaml, data.csv, data/), on
// the shared V1_01 clip and on small layouts written here, including the bad-input cases.
#include "core/io/euroc_layout.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/io/sequence_layout.h"
#include "core/util/error.h"
#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

std::string SensorYaml(const std::string& t_bs, const std::string& intrinsics,
                       const std::string& extra = "") {
  return "%YAML:1.0\n"
         "sensor_type: camera\n"
         "T_BS:\n  cols: 4\n  rows: 4\n  data: [" +
         t_bs +
         "]\n"
         "rate_hz: 20\n"
         "resolution: [64, 48]\n"
         "camera_model: pinhole\n"
         "intrinsics: [" +
         intrinsics +
         "] #fu, fv, cu, cv\n"
         "distortion_model: radial-tangential\n"
         "distortion_coefficients: [-0.28, 0.07, 0.0002, 0.00002]\n" +
         extra;
}

const char* kBodyCam0 =
    "0.0148655429818, -0.999880929698, 0.00414029679422, -0.0216401454975, 0.999557249008, "
    "0.0149672133247, 0.025715529948, -0.064676986768, -0.0257744366974, 0.00375618835797, "
    "0.999660727178, 0.00981073058949, 0.0, 0.0, 0.0, 1.0";
const char* kBodyCam1 =
    "0.0125552670891, -0.999755099723, 0.0182237714554, -0.0198435579556, 0.999598781151, "
    "0.0130119051815, 0.0251588363115, 0.0453689425024, -0.0253898008918, 0.0179005838253, "
    "0.999517347078, 0.00786212447038, 0.0, 0.0, 0.0, 1.0";

class EurocLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    mav_ = dir_ / "seq/mav0";
    cv::setRNGSeed(3);
    for (const char* cam : {"cam0", "cam1"}) {
      fs::create_directories(mav_ + "/" + cam + "/data");
      std::string csv = "#timestamp [ns],filename\n";
      for (int i = 0; i < 3; ++i) {
        const std::string name = std::to_string(kStart + i * kStep) + ".png";
        cv::Mat image(48, 64, CV_8UC1);
        cv::randu(image, 0, 256);
        EXPECT_TRUE(cv::imwrite(mav_ + "/" + cam + "/data/" + name, image));
        csv += std::to_string(kStart + i * kStep) + "," + name + "\n";
      }
      test::WriteFileBytes(mav_ + "/" + cam + "/data.csv", csv);
    }
    WriteSensors("", "");
  }

  void WriteSensors(const std::string& extra0, const std::string& extra1) const {
    test::WriteFileBytes(mav_ + "/cam0/sensor.yaml",
                         SensorYaml(kBodyCam0, "45.8654, 45.7296, 32.7215, 24.8375", extra0));
    test::WriteFileBytes(mav_ + "/cam1/sensor.yaml",
                         SensorYaml(kBodyCam1, "45.7587, 45.6134, 33.9999, 25.5238", extra1));
  }

  void Replace(const std::string& file, const std::string& from, const std::string& to) const {
    std::string text = test::ReadFileBytes(file);
    const size_t at = text.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    text.replace(at, from.size(), to);
    test::WriteFileBytes(file, text);
  }

  std::string OpenError() const {
    try {
      OpenEurocSequence(dir_ / "seq");
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  static constexpr int64_t kStart = 1403715273262142976;
  static constexpr int64_t kStep = 50000000;
  test::TempDir dir_;
  std::string mav_;
};

TEST_F(EurocLayoutTest, ReadsTheLayoutWithExactTimestamps) {
  const StereoSequence seq = OpenSequence(dir_ / "seq", SequenceLayout::kAuto);
  EXPECT_EQ(seq.layout(), "euroc");
  ASSERT_EQ(seq.size(), 3u);
  ASSERT_EQ(seq.timestamps_ns().size(), 3u);
  EXPECT_EQ(seq.timestamps_ns()[1], kStart + kStep);
  EXPECT_DOUBLE_EQ(seq.timestamps()[1], static_cast<double>(kStart + kStep) * 1e-9);
  EXPECT_TRUE(seq.rectified_on_load());
  ASSERT_TRUE(seq.T_body_cam0().has_value());
  EXPECT_NEAR(seq.T_body_cam0()->translation().x(), -0.0216401454975, 1e-12);
  EXPECT_NEAR(seq.camera().baseline, 0.1100, 0.001);
  const StereoFrame frame = seq.Read(2);
  EXPECT_EQ(frame.left.cols, 64);
  EXPECT_EQ(frame.right.rows, 48);
  // The mav0 folder itself opens too.
  EXPECT_EQ(OpenEurocSequence(mav_).size(), 3u);
}

TEST_F(EurocLayoutTest, BodyPosesComeThroughTBS) {
  const StereoSequence seq = OpenEurocSequence(dir_ / "seq");
  Pose motion = Pose::Identity();
  motion.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);  // 1 m along the rectified axis
  const Pose cam = seq.OutputPose(motion, false);
  const Pose body = seq.OutputPose(motion, true);
  EXPECT_NEAR(cam.translation().norm(), 1.0, 1e-12);
  EXPECT_NEAR(body.translation().norm(), 1.0, 1e-12);
  // EuRoC's cam0 looks along the body's z axis (its T_BS): forward is +z of the body too.
  EXPECT_GT(body.translation().z(), 0.99);
}

TEST_F(EurocLayoutTest, NamesTheBadFileAndKey) {
  auto expect = [&](const std::vector<std::string>& parts) {
    const std::string message = OpenError();
    for (const std::string& p : parts) {
      EXPECT_NE(message.find(p), std::string::npos) << "'" << p << "' not in: " << message;
    }
  };
  const std::string yaml0 = mav_ + "/cam0/sensor.yaml";
  const std::string yaml1 = mav_ + "/cam1/sensor.yaml";
  Replace(yaml0, "rate_hz: 20\n", "");
  expect({yaml0, "rate_hz", "missing"});
  WriteSensors("", "");
  Replace(yaml1, "radial-tangential", "kannala-brandt");
  expect({yaml1, "distortion_model", "kannala-brandt"});
  WriteSensors("", "");
  Replace(yaml0, "camera_model: pinhole", "camera_model: omni");
  expect({yaml0, "camera_model", "omni"});
  WriteSensors("", "");
  Replace(yaml1, "resolution: [64, 48]", "resolution: [64, 40]");
  expect({"resolutions differ"});
  WriteSensors("", "");
  Replace(yaml1, "rate_hz: 20", "rate_hz: 10");
  expect({"rates differ"});
  WriteSensors("", "");
  Replace(yaml0, "intrinsics: [45.8654, 45.7296,", "intrinsics: [45.8654,");
  expect({yaml0, "intrinsics", "expected 4 numbers"});
  WriteSensors("", "");
  Replace(yaml0, "  data: [", "  data: [x, ");
  expect({yaml0, "T_BS"});
  WriteSensors("", "");
  test::WriteFileBytes(yaml1, "%YAML:1.0\nsensor_type: camera\nT_BS: [1, 2\n");
  expect({yaml1, "YAML"});
  WriteSensors("", "");
  ASSERT_TRUE(OpenError().empty()) << OpenError();

  // A row whose image is missing, an image without a row, a malformed row.
  const std::string csv = mav_ + "/cam1/data.csv";
  const std::string second = std::to_string(kStart + kStep) + ".png";
  fs::rename(mav_ + "/cam1/data/" + second, dir_ / second);
  expect({csv + ":3:", second, "does not exist"});
  fs::rename(dir_ / second, mav_ + "/cam1/data/" + second);
  ASSERT_TRUE(OpenError().empty()) << OpenError();
  cv::Mat extra(48, 64, CV_8UC1, cv::Scalar(7));
  ASSERT_TRUE(cv::imwrite(mav_ + "/cam0/data/1403715999000000000.png", extra));
  expect({"1403715999000000000.png", "no row"});
  fs::remove(mav_ + "/cam0/data/1403715999000000000.png");
  Replace(csv, std::to_string(kStart + kStep) + ",", "12ab,");
  expect({csv + ":3:", "timestamp_ns,filename"});
}

TEST_F(EurocLayoutTest, ImagesOfTheWrongSizeAreRejected) {
  cv::Mat small(40, 64, CV_8UC1, cv::Scalar(1));
  const std::string first = mav_ + "/cam0/data/" + std::to_string(kStart) + ".png";
  ASSERT_TRUE(cv::imwrite(first, small));
  ASSERT_TRUE(cv::imwrite(mav_ + "/cam1/data/" + std::to_string(kStart) + ".png", small));
  const std::string message = OpenError();
  EXPECT_NE(message.find(first), std::string::npos) << message;
  EXPECT_NE(message.find("64x40"), std::string::npos) << message;
}

TEST(EurocSharedClip, OpensTheRecordedV101Frames) {
  const std::string dir = test::SharedDataDir() + "/euroc/V1_01_micro";
  STEREOVO_REQUIRE_SHARED_DATA(dir);
  const StereoSequence seq = OpenSequence(dir, SequenceLayout::kAuto);
  EXPECT_EQ(seq.layout(), "euroc");
  ASSERT_EQ(seq.size(), 60u);
  EXPECT_EQ(seq.timestamps_ns().front(), 1403715273262142976);
  // EuRoC's cameras: 752x480, an 11 cm baseline, turned by about 0.6 deg against the rectified
  // pair.
  EXPECT_EQ(seq.camera().width, 752);
  EXPECT_NEAR(seq.camera().baseline, 0.110, 0.001);
  EXPECT_GT(seq.camera().fx, 400.0);
  EXPECT_LT(seq.camera().fx, 460.0);
  const StereoFrame frame = seq.Read(59);
  EXPECT_EQ(frame.left.rows, 480);
}

}  // namespace
}  // namespace stereovo
