// Runs the built `stereovo eval` binary on trajectory files written by the tests.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/imgcodecs.hpp>

#include "core/config/text_parsing.h"
#include "core/io/loop_file.h"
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

// The position of `key` among the object's keys, or -1.
int KeyIndex(const nlohmann::ordered_json& object, const std::string& key) {
  const std::vector<std::string> keys = test::JsonKeys(object);
  const auto it = std::find(keys.begin(), keys.end(), key);
  return it == keys.end() ? -1 : static_cast<int>(it - keys.begin());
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
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  // The first estimate's fields and metrics, then the settings of the evaluation.
  const std::vector<std::string> keys = {"label",
                                         "gt",
                                         "est",
                                         "est_file_frames",
                                         "truncated",
                                         "frames",
                                         "path_length_m",
                                         "segments",
                                         "t_err_pct",
                                         "r_err_deg_per_100m",
                                         "ate_rmse_m",
                                         "ate_mean_m",
                                         "ate_max_m",
                                         "rpe_pairs",
                                         "rpe_trans_rmse_m",
                                         "rpe_rot_rmse_deg",
                                         "endpoint_error_m",
                                         "drift_pct",
                                         "per_length",
                                         "ate_alignment",
                                         "ate_scale",
                                         "rpe_1m_pairs",
                                         "rpe_1m_trans_rmse_m",
                                         "rpe_1m_rot_rmse_deg",
                                         "rpe_1s_pairs",
                                         "rpe_1s_trans_rmse_m",
                                         "rpe_1s_rot_rmse_deg",
                                         "paired_by",
                                         "associated_poses",
                                         "association_max_diff_s",
                                         "gt_file_frames",
                                         "gt_constant_rate_frames",
                                         "lengths_m",
                                         "step_frames",
                                         "kitti_precision",
                                         "gt_file",
                                         "gt_times",
                                         "associate",
                                         "t_max_diff_s",
                                         "t_offset_s",
                                         "align"};
  EXPECT_EQ(test::JsonKeys(j), keys) << j.dump(2);
  EXPECT_FALSE(j.contains("estimates"));
  EXPECT_EQ(j["label"], "est");
  EXPECT_EQ(j["gt"], Gt());
  EXPECT_EQ(j["est"], Est());
  EXPECT_EQ(j["frames"], 300);
  EXPECT_EQ(j["est_file_frames"], 300);
  EXPECT_EQ(j["gt_file_frames"], 300);
  EXPECT_EQ(j["truncated"], false);
  EXPECT_EQ(j["lengths_m"], nlohmann::ordered_json({50.0, 100.0}));
  for (const char* key : {"t_err_pct", "r_err_deg_per_100m", "ate_rmse_m", "rpe_trans_rmse_m",
                          "rpe_rot_rmse_deg", "endpoint_error_m", "drift_pct", "path_length_m"}) {
    EXPECT_TRUE(j[key].is_number()) << key << ": " << j[key];
  }
  EXPECT_GT(j["t_err_pct"].get<double>(), 1.0);  // the estimate is 2 % longer
  EXPECT_GT(j["segments"].get<int>(), 0);
  ASSERT_EQ(j["per_length"].size(), 2u);
  EXPECT_EQ(j["per_length"][0]["length_m"], 50.0);
  EXPECT_EQ(j["per_length"][1]["length_m"], 100.0);
  EXPECT_EQ(j["per_length"][0]["segments"].get<int>() + j["per_length"][1]["segments"].get<int>(),
            j["segments"].get<int>());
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
  // That one stretch only.
  EXPECT_EQ(test::ReadJsonFile(json)["gt_constant_rate_frames"],
            nlohmann::ordered_json::parse("[[0, 11]]"));
  // The smooth synthetic drive of the other tests turns at a constant rate by design: no warning.
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50 --json " + json, &out), 0);
  EXPECT_EQ(out.find("rotation rate"), std::string::npos) << out;
  nlohmann::ordered_json smooth = test::ReadJsonFile(json);
  ASSERT_TRUE(smooth.contains("gt_constant_rate_frames")) << smooth.dump(2);
  EXPECT_EQ(smooth["gt_constant_rate_frames"], nlohmann::ordered_json::array());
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
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  // The first estimate's metrics at the top level, then the list of all estimates.
  EXPECT_EQ(j["label"], "first");
  EXPECT_GE(KeyIndex(j, "t_err_pct"), 0) << j.dump(2);
  EXPECT_LT(KeyIndex(j, "t_err_pct"), KeyIndex(j, "estimates")) << j.dump(2);
  const nlohmann::ordered_json& list = j["estimates"];
  ASSERT_EQ(list.size(), 2u) << j.dump(2);
  EXPECT_EQ(list[0]["label"], "first");
  EXPECT_EQ(list[1]["label"], "second");
  EXPECT_EQ(list[1]["est"], dir_ / "est2.txt");
  EXPECT_EQ(list[0]["t_err_pct"], j["t_err_pct"]);
  EXPECT_NE(list[1]["t_err_pct"], j["t_err_pct"]);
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
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["frames"], 250);
  EXPECT_EQ(j["truncated"], true);
  EXPECT_EQ(j["est_file_frames"], 250);
  EXPECT_EQ(j["gt_file_frames"], 300);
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

// A loops file as `run` writes it, of loops between the frame pairs given.
void WriteLoops(const std::string& path, const std::vector<std::pair<int, int>>& frames) {
  std::vector<LoopFileEntry> loops;
  for (const auto& [a, b] : frames) {
    LoopFileEntry e;
    e.keyframe_a = a / 3;
    e.keyframe_b = b / 3;
    e.frame_a = a;
    e.frame_b = b;
    e.inliers = 120;
    e.inlier_ratio = 0.6;
    e.T_a_b = Pose::Identity();
    loops.push_back(e);
  }
  WriteLoopFile(path, loops);
}

TEST_F(EvalCommandTest, LoopsAreDrawnOnThePlotAndCounted) {
  const std::string loops = dir_ / "loops.txt";
  WriteLoops(loops, {{10, 200}, {50, 250}});
  std::string out;
  const std::string plain = dir_ / "plain.png";
  const std::string looped = dir_ / "looped.png";
  const std::string json = dir_ / "l.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50 --plot " + plain, &out), 0)
      << out;
  EXPECT_EQ(out.find("loops:"), std::string::npos) << out;
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50 --plot " + looped +
                     " --loops " + loops + " --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("loops: 2 in " + loops + ", 2 drawn on est"), std::string::npos) << out;
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["loops_file"], loops);
  EXPECT_EQ(j["loops"], 2);
  EXPECT_EQ(j["loops_drawn"], 2);
  const cv::Mat a = cv::imread(plain);
  const cv::Mat b = cv::imread(looped);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(cv::norm(a, b, cv::NORM_INF), 0.0);

  // A header-only file: no loops, the plot as without --loops.
  WriteLoops(loops, {});
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 50 --plot " + looped +
                     " --loops " + loops,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find("loops: 0 in " + loops), std::string::npos) << out;
  EXPECT_EQ(ReadFileText(plain), ReadFileText(looped));
}

// Each loop's relative pose against the ground truth's: a loop with the true relative pose of
// its frames is right; one claiming frames 200 m apart are at the same place is wrong.
TEST_F(EvalCommandTest, LoopsAreCheckedAgainstTheGroundTruth) {
  const std::vector<Pose> gt = Drive(300, 1.0);
  LoopFileEntry right;
  right.keyframe_a = 1;
  right.keyframe_b = 2;
  right.frame_a = 20;
  right.frame_b = 280;
  right.inliers = 100;
  right.inlier_ratio = 0.5;
  right.T_a_b = gt[20].inverse() * gt[280];
  LoopFileEntry wrong = right;
  wrong.keyframe_b = 3;
  wrong.frame_b = 290;
  wrong.T_a_b = Pose::Identity();
  const std::string loops = dir_ / "loops.txt";
  WriteLoopFile(loops, {right, wrong});
  const std::string json = dir_ / "l.json";
  std::string out;
  ASSERT_EQ(
      Eval("--gt " + Gt() + " --est " + Est() + " --loops " + loops + " --json " + json, &out), 0)
      << out;
  EXPECT_NE(out.find("loops: 2 in " + loops), std::string::npos) << out;
  EXPECT_NE(out.find("; 1 beyond 0.3 m or 1 deg"), std::string::npos) << out;
  const nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["loops_wrong"], 1);
  ASSERT_EQ(j["loop_errors_m"].size(), 2u);
  // The ground truth file holds 9 significant digits.
  EXPECT_LT(j["loop_errors_m"][0].get<double>(), 1e-5);
  EXPECT_LT(j["loop_errors_deg"][0].get<double>(), 1e-3);
  EXPECT_GT(j["loop_errors_m"][1].get<double>(), 100.0);
}

TEST_F(EvalCommandTest, LoopsNeedFramesOfTheEstimate) {
  const std::string loops = dir_ / "loops.txt";
  WriteLoops(loops, {{10, 200}});
  std::string out;

  // Frame 300 of a 300-pose estimate: the loops file of another run.
  WriteLoops(loops, {{10, 200}, {100, 300}});
  const std::string png = dir_ / "p.png";
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --plot " + png + " --loops " + loops, &out),
            2)
      << out;
  EXPECT_NE(out.find(loops + ": loop 2 joins frames 100 and 300, but the estimate " + Est() +
                     " has 300 poses"),
            std::string::npos)
      << out;
  EXPECT_FALSE(std::filesystem::exists(png));

  test::WriteTextFile(loops, "# stereovo loops v1\n1 2 10 20 30 0.5 0 0 0 0 0 0 2\n");
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --plot " + png + " --loops " + loops, &out),
            2)
      << out;
  EXPECT_NE(out.find(loops + ":2: the quaternion is not a unit quaternion"), std::string::npos)
      << out;
  EXPECT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --plot " + png + " --loops " +
                     (dir_ / "missing.txt"),
                 &out),
            2)
      << out;
  EXPECT_NE(out.find("missing.txt"), std::string::npos) << out;
}

TEST_F(EvalCommandTest, LoopsOutsideTheEvaluatedPosesAreNotDrawn) {
  // The ground truth is shorter: the first 250 of the estimate's 300 poses are evaluated.
  WriteKittiPoses(dir_ / "gt250.txt", Drive(250, 1.0));
  const std::string loops = dir_ / "loops.txt";
  WriteLoops(loops, {{10, 200}, {50, 280}});
  std::string out;
  const std::string json = dir_ / "l.json";
  ASSERT_EQ(Eval("--gt " + (dir_ / "gt250.txt") + " --est " + Est() +
                     " --allow-truncate --lengths 50 --plot " + (dir_ / "p.png") + " --loops " +
                     loops + " --json " + json,
                 &out),
            0)
      << out;
  EXPECT_NE(out.find(loops + ": 1 of 2 loops join a frame that is not among the evaluated poses"),
            std::string::npos)
      << out;
  EXPECT_NE(out.find("loops: 2 in " + loops + ", 1 drawn on est"), std::string::npos) << out;
  EXPECT_EQ(test::ReadJsonFile(json)["loops_drawn"], 1);
}

TEST_F(EvalCommandTest, TooShortClipReportsZeroSegments) {
  std::string out;
  const std::string json = dir_ / "z.json";
  ASSERT_EQ(Eval("--gt " + Gt() + " --est " + Est() + " --lengths 400,800 --json " + json, &out), 0)
      << out;
  EXPECT_NE(out.find("no KITTI segments"), std::string::npos) << out;
  nlohmann::ordered_json j = test::ReadJsonFile(json);
  EXPECT_EQ(j["segments"], 0);
  ASSERT_TRUE(j.contains("t_err_pct")) << j.dump(2);
  EXPECT_TRUE(j["t_err_pct"].is_null()) << j["t_err_pct"];
  EXPECT_TRUE(j["r_err_deg_per_100m"].is_null()) << j["r_err_deg_per_100m"];
  ASSERT_EQ(j["per_length"].size(), 2u);
  EXPECT_EQ(j["per_length"][1]["segments"], 0);
  EXPECT_TRUE(j["per_length"][1]["t_err_pct"].is_null());
  EXPECT_TRUE(j["ate_rmse_m"].is_number());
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
