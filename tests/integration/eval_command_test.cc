// Runs the built `stereovo eval` binary on trajectory files written by the tests.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::vector<Pose> Drive(int frames, double scale) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    const double a = i / 150.0;
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() =
        scale * Eigen::Vector3d(150.0 * (1.0 - std::cos(a)), 0.0, 150.0 * std::sin(a));
    poses.push_back(T);
  }
  return poses;
}

std::string ReadAll(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

class EvalCommandTest : public ::testing::Test {
 protected:
  void SetUp() override {
    WriteKittiPoses(dir_ / "gt.txt", Drive(300, 1.0));
    WriteKittiPoses(dir_ / "est.txt", Drive(300, 1.02));
  }

  int Eval(const std::string& flags, std::string* out) {
    return test::RunShell(test::StereovoBinary() + " eval " + flags, out);
  }

  std::string Gt() const { return dir_ / "gt.txt"; }
  std::string Est() const { return dir_ / "est.txt"; }

  test::TempDir dir_;
};

TEST_F(EvalCommandTest, WritesJsonWithAllKeys) {
  std::string out;
  const std::string json = dir_ / "m.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50,100 --json " + json, &out), 0)
      << out;
  EXPECT_NE(out.find("t_err [%]"), std::string::npos) << out;
  const std::string text = ReadAll(json);
  for (const char* key :
       {"t_err_pct", "r_err_deg_per_100m", "segments", "ate_rmse_m", "rpe_trans_rmse_m",
        "rpe_rot_rmse_deg", "endpoint_error_m", "drift_pct", "path_length_m", "frames",
        "per_length", "length_m", "\"gt\"", "\"est\""}) {
    EXPECT_NE(text.find(key), std::string::npos) << key << "\n" << text;
  }
  EXPECT_EQ(text.find("estimates"), std::string::npos);
  EXPECT_NE(text.find("\"frames\": 300"), std::string::npos) << text;
}

TEST_F(EvalCommandTest, WarnsAboutInterpolatedGroundTruth) {
  // The shared clip's ground truth turns at one constant rate over frames 0-11.
  const std::string gt = test::SharedDataDir() + "/kitti/poses/06.txt";
  STEREOVO_REQUIRE_SHARED_DATA(gt);
  std::string out;
  const std::string json = dir_ / "w.json";
  ASSERT_EQ(Eval("--gt " + gt + " --est " + gt + " --lengths 10,20 --json " + json, &out), 0)
      << out;
  EXPECT_NE(out.find("frames 0-11: the rotation rate is constant"), std::string::npos) << out;
  const std::string text = ReadAll(json);
  const size_t key = text.find("\"gt_constant_rate_frames\"");
  ASSERT_NE(key, std::string::npos) << text;
  const std::string field = text.substr(key, text.find("\"lengths_m\"", key) - key);
  EXPECT_NE(field.find("[0, 11]"), std::string::npos) << field;
  EXPECT_EQ(std::count(field.begin(), field.end(), '['), 2) << field;  // that one stretch only
  // The smooth synthetic drive of the other tests turns at a constant rate by design: no warning.
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50 --json " + json, &out), 0);
  EXPECT_EQ(out.find("rotation rate"), std::string::npos) << out;
  EXPECT_NE(ReadAll(json).find("\"gt_constant_rate_frames\": []"), std::string::npos);
}

TEST_F(EvalCommandTest, SeveralEstimatesKeepFirstAtTopLevel) {
  WriteKittiPoses(dir_ / "est2.txt", Drive(300, 0.97));
  std::string out;
  const std::string json = dir_ / "m.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --est " + (dir_ / "est2.txt") +
                     " --label first --label second --lengths 50 --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("first"), std::string::npos);
  EXPECT_NE(out.find("second"), std::string::npos);
  const std::string text = ReadAll(json);
  EXPECT_NE(text.find("\"estimates\""), std::string::npos);
  EXPECT_LT(text.find("\"t_err_pct\""), text.find("\"estimates\"")) << text;
  EXPECT_NE(text.find("\"label\": \"second\""), std::string::npos);
  EXPECT_NE(Eval("--gt " + Gt() + " --est " + Est() + " --label a --label b", &out), 0);
}

TEST_F(EvalCommandTest, FrameCountMismatchIsBadInputUnlessTruncating) {
  WriteKittiPoses(dir_ / "short.txt", Drive(250, 1.0));
  std::string out;
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + (dir_ / "short.txt"), &out), 2) << out;
  EXPECT_NE(out.find("short.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("gt.txt"), std::string::npos) << out;
  EXPECT_NE(out.find("250"), std::string::npos) << out;
  EXPECT_NE(out.find("300"), std::string::npos) << out;

  const std::string json = dir_ / "t.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + (dir_ / "short.txt") +
                     " --allow-truncate --lengths 50 --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("first 250 frames"), std::string::npos) << out;
  const std::string text = ReadAll(json);
  EXPECT_NE(text.find("\"frames\": 250"), std::string::npos) << text;
  EXPECT_NE(text.find("\"truncated\": true"), std::string::npos) << text;
}

TEST_F(EvalCommandTest, MalformedPoseFileNamesFileAndLine) {
  std::ofstream(dir_ / "bad.txt") << "1 0 0 0 0 1 0 0 0 0 1 0\n"
                                  << "1 0 0 0 0 1 0 0 0 0 1 0.5\n"
                                  << "1 0 0 0 0 1 0 zero 0 0 1 1\n";
  std::string out;
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + (dir_ / "bad.txt"), &out), 2) << out;
  EXPECT_NE(out.find("bad.txt:3"), std::string::npos) << out;
  EXPECT_EQ(Eval("--gt " + (dir_ / "missing.txt") + " --est " + Est(), &out), 2) << out;
  EXPECT_EQ(Eval("--gt " + Gt(), &out), 2) << out;
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 100,abc", &out), 2) << out;
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 0", &out), 2) << out;
}

TEST_F(EvalCommandTest, WritesValidPlot) {
  std::string out;
  const std::string png = dir_ / "plot.png";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50,100,150 --plot " + png, &out),
            0)
      << out;
  const cv::Mat img = cv::imread(png);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, 1600);
  EXPECT_EQ(img.rows, 800);
  EXPECT_NE(Eval("--gt " + Gt() + " --est " + Est() + " --plot " + (dir_ / "noext"), &out), 0);
  // Plots are written as PNG only.
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --plot " + (dir_ / "plot.jpg"), &out), 2);
  EXPECT_NE(out.find("use the extension .png, not '.jpg'"), std::string::npos) << out;
  EXPECT_FALSE(std::filesystem::exists(dir_ / "plot.jpg"));
}

TEST_F(EvalCommandTest, TooShortClipReportsZeroSegments) {
  std::string out;
  const std::string json = dir_ / "z.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 400,800 --json " + json, &out), 0)
      << out;
  EXPECT_NE(out.find("no KITTI segments"), std::string::npos) << out;
  const std::string text = ReadAll(json);
  EXPECT_NE(text.find("\"segments\": 0"), std::string::npos) << text;
  EXPECT_NE(text.find("\"t_err_pct\": null"), std::string::npos) << text;
}

TEST_F(EvalCommandTest, ReadsTumFiles) {
  Trajectory tum;
  tum.poses = Drive(300, 1.0);
  for (size_t i = 0; i < tum.poses.size(); ++i) tum.timestamps.push_back(0.1 * i);
  WriteTumTrajectory(dir_ / "gt.tum", tum);
  std::string out;
  ASSERT_EQ(Eval("--gt " + (dir_ / "gt.tum") + " --est " + Est() + " --lengths 50", &out), 0)
      << out;
  EXPECT_NE(out.find("300"), std::string::npos) << out;
}

}  // namespace
}  // namespace stereovo
