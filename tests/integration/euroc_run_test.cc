// `stereovo run` on the shared EuRoC clip (../shared/data/euroc/V1_01_micro): 60 raw, distorted
// stereo frames of V1_01_easy while the drone rests on the ground. The run rectifies them on
// load; the estimate must stay still, carry data.csv's timestamps, and the rectified rows must
// agree to a tenth of a pixel.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/euroc_layout.h"
#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::string ClipDir() { return test::SharedDataDir() + "/euroc/V1_01_micro"; }

// The first column of data.csv (timestamps in ns), as written there.
std::vector<std::string> CsvTimes(const std::string& path) {
  std::vector<std::string> times;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    times.push_back(line.substr(0, line.find(',')));
  }
  return times;
}

// The first column of a TUM file.
std::vector<std::string> TumTimes(const std::string& path) {
  std::vector<std::string> times;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    times.push_back(line.substr(0, line.find(' ')));
  }
  return times;
}

class EurocRunTest : public ::testing::Test {
 protected:
  void SetUp() override { STEREOVO_REQUIRE_SHARED_DATA(ClipDir()); }

  // Runs ba on the clip; fills the trajectory file and the report.
  void Run(const std::string& extra, const std::string& output,
           nlohmann::ordered_json* report) const {
    std::string out;
    const std::string report_path = output + ".json";
    ASSERT_EQ(
        test::RunShell(test::StereovoBinary() + " run --quiet --mode ba --sequence " + ClipDir() +
                           " --output " + output + " --report " + report_path + " " + extra,
                       &out),
        0)
        << out;
    *report = test::ReadJsonFile(report_path);
  }

  test::TempDir dir_;
};

TEST_F(EurocRunTest, RestingClipStaysStillWithTheDatasetsTimestamps) {
  const std::string output = dir_ / "v101.tum";
  nlohmann::ordered_json report;
  Run("--format tum", output, &report);
  EXPECT_EQ(report["layout"], "euroc");
  EXPECT_EQ(report["frames"], 60);
  EXPECT_EQ(report["lost_frames"], 0);

  // 60 poses whose times are data.csv's nanoseconds, written as seconds with 9 decimals.
  const std::vector<std::string> csv = CsvTimes(ClipDir() + "/mav0/cam0/data.csv");
  const std::vector<std::string> tum = TumTimes(output);
  ASSERT_EQ(csv.size(), 60u);
  ASSERT_EQ(tum.size(), 60u);
  for (size_t i = 0; i < csv.size(); ++i) {
    EXPECT_EQ(tum[i], csv[i].substr(0, csv[i].size() - 9) + "." + csv[i].substr(csv[i].size() - 9))
        << "pose " << i;
  }

  // The drone rests (ground truth moves about 2 mm): under 1 cm and 0.2 deg from the start.
  const Trajectory trajectory = ReadTumTrajectory(output);
  ASSERT_EQ(trajectory.size(), 60u);
  double max_m = 0.0, max_deg = 0.0;
  for (const Pose& p : trajectory.poses) {
    max_m = std::max(max_m, p.translation().norm());
    max_deg = std::max(max_deg, RotationAngle(p.linear()) * 180.0 / M_PI);
  }
  EXPECT_LT(max_m, 0.01);
  EXPECT_LT(max_deg, 0.2);
  std::printf("resting clip: largest motion %.4f m, %.4f deg\n", max_m, max_deg);

  // Rectified on load: EuRoC's lenses, 11 cm, and rows that agree.
  const nlohmann::ordered_json& rect = report["rectification"];
  EXPECT_TRUE(rect["rectified_on_load"].get<bool>());
  EXPECT_NEAR(rect["baseline_m"].get<double>(), 0.110, 0.001);
  const nlohmann::ordered_json& rows = rect["row_offset"];
  EXPECT_GT(rows["samples"].get<int>(), 1000);
  EXPECT_LE(rows["median_abs_px"].get<double>(), 0.1) << rows.dump();
  std::printf("row offsets: %s\n", rows.dump().c_str());
  EXPECT_TRUE(report["stages"].contains("rectify"));
}

TEST_F(EurocRunTest, BodyFramePosesAreTheCameraPosesThroughTBS) {
  nlohmann::ordered_json camera_report, body_report;
  Run("", dir_ / "camera.txt", &camera_report);
  Run("--frame body", dir_ / "body.txt", &body_report);
  EXPECT_EQ(body_report["frame"], "body");
  const std::vector<Pose> camera = ReadKittiPoses(dir_ / "camera.txt");
  const std::vector<Pose> body = ReadKittiPoses(dir_ / "body.txt");
  ASSERT_EQ(camera.size(), body.size());
  // T_B0_Bi = T_BS T_C0_Ci T_BS^-1, with cam0's T_BS.
  Pose T_bs;
  ReadEurocSensorYaml(ClipDir() + "/mav0/cam0/sensor.yaml", &T_bs);
  for (size_t i = 0; i < camera.size(); ++i) {
    const Pose expected = T_bs * camera[i] * T_bs.inverse();
    EXPECT_LT((expected.matrix() - body[i].matrix()).cwiseAbs().maxCoeff(), 1e-6) << "pose " << i;
  }
}

// run --gt takes what eval takes: a timed ground truth (here the clip's TUM file of the body) is
// paired with the frames by time, and the evaluation is in the report.
TEST_F(EurocRunTest, GroundTruthWithTimesIsPairedByTime) {
  nlohmann::ordered_json report;
  Run("--frame body --gt " + ClipDir() + "/groundtruth_body.tum", dir_ / "body.txt", &report);
  ASSERT_TRUE(report.contains("evaluation")) << report.dump(2);
  // At rest: the ground truth moves about 2 mm, the estimate under 1 cm.
  EXPECT_LT(report["evaluation"]["ate_rmse_m"].get<double>(), 0.01);
}

// A broken EuRoC folder (the clip's images linked, a sensor.yaml without its distortion model)
// ends with exit status 2 and one line naming the file and the key, and writes nothing.
TEST(EurocBadInput, MissingSensorKeyExitsWithTwo) {
  STEREOVO_REQUIRE_SHARED_DATA(ClipDir());
  namespace fs = std::filesystem;
  test::TempDir dir;
  const fs::path mav = fs::path(dir.path()) / "seq" / "mav0";
  for (const char* cam : {"cam0", "cam1"}) {
    const fs::path from = fs::path(ClipDir()) / "mav0" / cam;
    fs::create_directories(mav / cam);
    fs::create_directory_symlink(from / "data", mav / cam / "data");
    fs::copy_file(from / "data.csv", mav / cam / "data.csv");
    std::ifstream in(from / "sensor.yaml");
    std::stringstream text;
    text << in.rdbuf();
    std::string yaml = text.str();
    if (std::string(cam) == "cam1") yaml.erase(yaml.find("distortion_model:"), 35);
    std::ofstream(mav / cam / "sensor.yaml") << yaml;
  }
  std::string out;
  const std::string output = dir / "out.txt";
  const int status = test::RunShell(test::StereovoBinary() + " run --sequence " + dir / "seq" +
                                        " --output " + output + " --mode pnp",
                                    &out);
  EXPECT_EQ(status, 2) << out;
  EXPECT_NE(out.find((mav / "cam1" / "sensor.yaml").string()), std::string::npos) << out;
  EXPECT_NE(out.find("key 'distortion_model': missing"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(output));
}

}  // namespace
}  // namespace stereovo
