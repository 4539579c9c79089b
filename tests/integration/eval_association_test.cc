// `stereovo eval` pairing poses by timestamp: the EuRoC ground-truth CSV (file or sequence
// folder), KITTI poses with --gt-times, the checks of the association, the alignments, and a
// run's TUM output against its KITTI output.
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/io/trajectory_io.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

constexpr int64_t kStart = 1403715273262142976;  // a EuRoC time, ns
constexpr int64_t kMs = 1000000;

// A curved drive, `count` poses `step_m` apart.
std::vector<Pose> Curve(int count, double step_m) {
  std::vector<Pose> poses;
  for (int i = 0; i < count; ++i) {
    const double s = step_m * i;
    const double a = s / 40.0;
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(a, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() =
        Eigen::Vector3d(40.0 * (1.0 - std::cos(a)), 0.1 * std::sin(s), 40.0 * std::sin(a));
    poses.push_back(T);
  }
  return poses;
}

// state_groundtruth_estimate0/data.csv of `poses` at 200 Hz from kStart, all 17 columns.
std::string EurocCsv(const std::vector<Pose>& poses) {
  std::string out =
      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
      "q_RS_y [], q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m "
      "s^-1], b_w_RS_S_x [rad s^-1], b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], "
      "b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], b_a_RS_S_z [m s^-2]\n";
  char line[512];
  for (size_t i = 0; i < poses.size(); ++i) {
    const Eigen::Quaterniond q(poses[i].linear());
    const Eigen::Vector3d p = poses[i].translation();
    std::snprintf(line, sizeof(line),
                  "%" PRId64 ",%.12f,%.12f,%.12f,%.15f,%.15f,%.15f,%.15f,0,0,0,0,0,0,0,0,0\n",
                  kStart + static_cast<int64_t>(i) * 5 * kMs, p.x(), p.y(), p.z(), q.w(), q.x(),
                  q.y(), q.z());
    out += line;
  }
  return out;
}

class EvalAssociationTest : public ::testing::Test {
 protected:
  // A EuRoC sequence folder with a 200 Hz ground truth over 4 s, and an estimate of the same
  // poses at 20 Hz (every tenth, 1 ms late: the camera's clock), in TUM with nanosecond times.
  void SetUp() override {
    gt_poses_ = Curve(800, 0.01);
    fs::create_directories(dir_ / "V1/mav0/state_groundtruth_estimate0");
    std::ofstream(dir_ / "V1/mav0/state_groundtruth_estimate0/data.csv") << EurocCsv(gt_poses_);
    Trajectory est;
    for (int i = 0; i < 800; i += 10) {
      est.poses.push_back(gt_poses_[i]);
      est.timestamps_ns.push_back(kStart + i * 5 * kMs + kMs);
      est.timestamps.push_back(static_cast<double>(est.timestamps_ns.back()) * 1e-9);
    }
    WriteTumTrajectory(dir_ / "est.tum", est);
  }

  int Eval(const std::string& flags, std::string* out) {
    return test::RunShell(test::StereovoBinary() + " eval " + flags, out);
  }

  std::string GtCsv() const { return dir_ / "V1/mav0/state_groundtruth_estimate0/data.csv"; }

  test::TempDir dir_;
  std::vector<Pose> gt_poses_;
};

TEST_F(EvalAssociationTest, EurocFolderIsPairedByTime) {
  std::string out;
  const std::string json = dir_ / "m.json";
  ASSERT_EQ(Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "est.tum") +
                     " --lengths 1,2 --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("80 of 80 poses associated by time"), std::string::npos) << out;
  EXPECT_NE(out.find("RPE 1s trans RMSE [m]"), std::string::npos) << out;
  const nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["gt"], dir_ / "V1");
  EXPECT_EQ(j["gt_file"], GtCsv());
  EXPECT_EQ(j["paired_by"], "time");
  EXPECT_EQ(j["associated_poses"], 80);
  EXPECT_EQ(j["frames"], 80);
  EXPECT_EQ(j["gt_file_frames"], 800);
  EXPECT_NEAR(j["association_max_diff_s"].get<double>(), 0.001, 1e-12);
  EXPECT_EQ(j["associate"], "auto");
  EXPECT_EQ(j["t_max_diff_s"], 0.01);
  EXPECT_EQ(j["align"], "se3");
  // The same poses: nothing but the rounding of the files.
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-8);
  EXPECT_LT(j["rpe_1m_trans_rmse_m"].get<double>(), 1e-8);
  EXPECT_GT(j["rpe_1m_pairs"].get<int>(), 5);  // 8 m of path
  EXPECT_EQ(j["rpe_1s_pairs"], 3);             // 3.95 s of poses
  EXPECT_LT(j["rpe_1s_rot_rmse_deg"].get<double>(), 1e-6);
  EXPECT_GT(j["segments"].get<int>(), 0);
  EXPECT_LT(j["t_err_pct"].get<double>(), 1e-4);

  // The CSV itself, and the plot of a time-paired estimate.
  const std::string png = dir_ / "p.png";
  ASSERT_EQ(Eval("--gt " + GtCsv() + " --est " + (dir_ / "est.tum") + " --plot " + png, &out), 0)
      << out;
  EXPECT_FALSE(cv::imread(png).empty());
}

TEST_F(EvalAssociationTest, OffsetToleranceAndTooFewPairs) {
  // 10 s late, after the ground truth's 4 s: nothing pairs (exit 2, naming the estimate) until
  // --t-offset takes it back.
  Trajectory late = ReadTrajectory(dir_ / "est.tum");
  for (int64_t& t : late.timestamps_ns) t += 10000 * kMs;
  WriteTumTrajectory(dir_ / "late.tum", late);
  std::string out;
  EXPECT_EQ(Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "late.tum"), &out), 2) << out;
  EXPECT_NE(out.find("late.tum: 0 of 80 poses are within --t-max-diff 0.01 s"), std::string::npos)
      << out;
  const std::string json = dir_ / "o.json";
  ASSERT_EQ(Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "late.tum") +
                     " --t-offset -10 --json " + json,
                 &out),
            0)
      << out;
  EXPECT_EQ(test::ReadJsonFile(json)["associated_poses"], 80);
  EXPECT_EQ(test::ReadJsonFile(json)["t_offset_s"], -10.0);
  // The 1 ms camera delay is beyond a 0.5 ms tolerance.
  EXPECT_EQ(
      Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "est.tum") + " --t-max-diff 0.0005", &out),
      2)
      << out;
  EXPECT_EQ(
      Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "est.tum") + " --t-max-diff -1", &out), 2)
      << out;
  EXPECT_NE(out.find("--t-max-diff"), std::string::npos) << out;
}

TEST_F(EvalAssociationTest, BadInputNamesFileAndLine) {
  std::string out;
  fs::create_directories(dir_ / "V2/state_groundtruth_estimate0");
  std::ofstream(dir_ / "V2/state_groundtruth_estimate0/data.csv")
      << "#timestamp,x,y,z,qw,qx,qy,qz\n1403715273262142976,0,0,0,1,0,0,0\n"
      << "1403715273267142912,0,0,0,1,0,0\n";
  EXPECT_EQ(Eval("--gt " + (dir_ / "V2") + " --est " + (dir_ / "est.tum"), &out), 2) << out;
  EXPECT_NE(out.find("V2/state_groundtruth_estimate0/data.csv:3"), std::string::npos) << out;
  fs::create_directories(dir_ / "empty");
  EXPECT_EQ(Eval("--gt " + (dir_ / "empty") + " --est " + (dir_ / "est.tum"), &out), 2) << out;
  EXPECT_NE(out.find("folder holds no ground truth"), std::string::npos) << out;
  // Pairing by time needs times on both sides.
  WriteKittiPoses(dir_ / "est.txt", ReadTrajectory(dir_ / "est.tum").poses);
  EXPECT_EQ(Eval("--gt " + GtCsv() + " --est " + (dir_ / "est.txt") + " --associate time", &out), 2)
      << out;
  EXPECT_NE(out.find("est.txt has no timestamps"), std::string::npos) << out;
  // A ground truth with times of its own takes no --gt-times.
  std::ofstream(dir_ / "times.txt") << "0\n";
  EXPECT_EQ(Eval("--gt " + GtCsv() + " --gt-times " + (dir_ / "times.txt") + " --est " +
                     (dir_ / "est.tum"),
                 &out),
            2)
      << out;
  EXPECT_NE(out.find("has timestamps of its own"), std::string::npos) << out;
  // --gt-times must have one time per pose.
  WriteKittiPoses(dir_ / "gt.txt", gt_poses_);
  EXPECT_EQ(Eval("--gt " + (dir_ / "gt.txt") + " --gt-times " + (dir_ / "times.txt") + " --est " +
                     (dir_ / "est.tum"),
                 &out),
            2)
      << out;
  EXPECT_NE(out.find("times.txt: has 1 timestamps for 800 poses"), std::string::npos) << out;
}

TEST_F(EvalAssociationTest, Sim3ReportsTheScale) {
  Trajectory small = ReadTrajectory(dir_ / "est.tum");
  for (Pose& T : small.poses) T.translation() *= 0.8;
  WriteTumTrajectory(dir_ / "small.tum", small);
  std::string out;
  const std::string json = dir_ / "s.json";
  ASSERT_EQ(Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "small.tum") +
                     " --align sim3 --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("ATE scale"), std::string::npos) << out;
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["align"], "sim3");
  EXPECT_EQ(j["ate_alignment"], "sim3");
  EXPECT_NEAR(j["ate_scale"].get<double>(), 1.25, 1e-6);
  EXPECT_LT(j["ate_rmse_m"].get<double>(), 1e-6);
  ASSERT_EQ(Eval("--gt " + (dir_ / "V1") + " --est " + (dir_ / "small.tum") +
                     " --align none --json " + json,
                 &out),
            0)
      << out;
  j = test::ReadJsonFile(json);
  EXPECT_EQ(j["ate_scale"], 1.0);
  EXPECT_GT(j["ate_rmse_m"].get<double>(), 0.1);
}

// The run's TUM output paired by time with a ground truth that has times (KITTI poses with
// --gt-times, or TUM) gives the numbers of its KITTI output against the KITTI poses. A 24-frame
// synthetic drive at half the KITTI image size, to keep the test quick.
TEST(EvalRunOutputs, TumOutputByTimeMatchesKittiOutputByIndex) {
  test::TempDir dir;
  SyntheticSequenceOptions synth;
  synth.frames = 24;
  synth.world.seed = 2;
  synth.camera.width = 620;
  synth.camera.height = 188;
  synth.camera.fx = synth.camera.fy = 0.5 * synth.camera.fx;
  synth.camera.cx = 310.0;
  synth.camera.cy = 94.0;
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir.path(), synth);
  const std::string times = info.sequence_dir + "/times.txt";
  std::string out;
  for (const char* format : {"kitti", "tum"}) {
    ASSERT_EQ(test::RunShell(test::StereovoBinary() + " run --quiet --mode pnp --format " + format +
                                 " --sequence " + info.sequence_dir + " --output " +
                                 (dir / ("pnp." + std::string(format))),
                             &out),
              0)
        << out;
  }
  Trajectory gt_tum;
  gt_tum.poses = ReadKittiPoses(info.poses_path);
  ReadTimesInto(times, &gt_tum);
  WriteTumTrajectory(dir / "gt.tum", gt_tum);

  auto eval = [&](const std::string& flags) {
    const std::string json = dir / "e.json";
    std::string log;
    EXPECT_EQ(
        test::RunShell(test::StereovoBinary() + " eval --lengths 5,10 --json " + json + " " + flags,
                       &log),
        0)
        << log;
    return test::ReadJsonFile(json);
  };
  const std::string kitti_gt = "--gt " + info.poses_path;
  const nlohmann::ordered_json by_index = eval(kitti_gt + " --est " + (dir / "pnp.kitti"));
  const nlohmann::ordered_json by_index_timed =
      eval(kitti_gt + " --gt-times " + times + " --est " + (dir / "pnp.kitti"));
  const nlohmann::ordered_json by_time =
      eval(kitti_gt + " --gt-times " + times + " --est " + (dir / "pnp.tum"));
  const nlohmann::ordered_json tum_by_time =
      eval("--gt " + (dir / "gt.tum") + " --est " + (dir / "pnp.tum"));
  const nlohmann::ordered_json tum_by_index = eval(kitti_gt + " --gt-times " + times + " --est " +
                                                   (dir / "pnp.tum") + " --associate index");
  EXPECT_EQ(by_index["paired_by"], "index");
  EXPECT_EQ(by_index_timed["paired_by"], "index");
  EXPECT_EQ(by_time["paired_by"], "time");
  EXPECT_EQ(tum_by_time["paired_by"], "time");
  EXPECT_EQ(by_time["associated_poses"], 24);
  EXPECT_EQ(by_time["association_max_diff_s"], 0.0);
  ASSERT_GT(by_index["segments"].get<int>(), 0);
  EXPECT_TRUE(by_index["rpe_1s_pairs"] == 0 && by_index["rpe_1s_trans_rmse_m"].is_null());
  EXPECT_EQ(by_time["rpe_1s_pairs"], 2);  // 0-1 s, 1-2 s

  const char* keys[] = {"t_err_pct",           "r_err_deg_per_100m",  "ate_rmse_m",
                        "ate_max_m",           "rpe_trans_rmse_m",    "rpe_rot_rmse_deg",
                        "rpe_1m_trans_rmse_m", "rpe_1m_rot_rmse_deg", "endpoint_error_m",
                        "drift_pct",           "path_length_m"};
  // Every pose paired one to one: the time association evaluates exactly what pairing by index
  // does, to the bit.
  for (const char* key : keys) EXPECT_EQ(by_time[key], tum_by_index[key]) << key;
  EXPECT_EQ(by_time["rpe_1s_trans_rmse_m"], tum_by_index["rpe_1s_trans_rmse_m"]);
  // The TUM file holds the same poses as the KITTI file to 9 decimals: the same numbers but for
  // that rounding, whichever ground-truth file gives the times.
  for (const nlohmann::ordered_json* other : {&by_time, &tum_by_time}) {
    EXPECT_EQ((*other)["frames"], by_index["frames"]);
    EXPECT_EQ((*other)["segments"], by_index["segments"]);
    EXPECT_EQ((*other)["rpe_1m_pairs"], by_index["rpe_1m_pairs"]);
    for (const char* key : keys) {
      const double a = by_index[key].get<double>();
      EXPECT_NEAR((*other)[key].get<double>(), a, 1e-6 + 1e-5 * std::fabs(a)) << key;
    }
    EXPECT_NEAR((*other)["rpe_1s_trans_rmse_m"].get<double>(),
                by_index_timed["rpe_1s_trans_rmse_m"].get<double>(), 1e-6);
  }
}

}  // namespace
}  // namespace stereovo
