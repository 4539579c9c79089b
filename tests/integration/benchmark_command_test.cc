// Runs the built `stereovo benchmark` and `stereovo compare` on a small dataset root made of the
// shared KITTI clip (linked, not copied) and a synthetic sequence rendered by the test.
#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "clip_util.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/trajectory_io.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

// ROOT/sequences/06 and ROOT/poses/06.txt link to the shared clip; ROOT/sequences/90 is a
// 40-frame synthetic drive with its ground truth, rendered once for the suite.
class BenchmarkCommandTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_dir_ = new test::TempDir();
    test::LinkClipIntoDatasetRoot(root_dir_->path());
    if (!fs::is_directory(*root_dir_ / "sequences/06")) return;  // SetUp skips or fails
    SyntheticSequenceOptions synth;
    synth.frames = 40;
    synth.world.seed = 2;
    synth.name = "90";
    WriteSyntheticSequence(root_dir_->path(), synth);
  }
  static void TearDownTestSuite() {
    delete root_dir_;
    root_dir_ = nullptr;
  }
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(test::SharedDataDir() + "/kitti/poses/06.txt");
  }

  int Stereovo(const std::string& args, std::string* out) {
    return test::RunShell(test::StereovoBinary() + " " + args, out);
  }
  // The trajectory file of a plain `stereovo run --mode ba` on sequence 90.
  std::string PlainBaRun90() {
    std::string log;
    const std::string out = dir_ / "direct90.txt";
    EXPECT_EQ(
        Stereovo("run --quiet --mode ba --sequence " + Root("sequences/90") + " --output " + out,
                 &log),
        0)
        << log;
    return test::ReadFile(out);
  }
  std::string Root(const std::string& sub = "") const {
    return sub.empty() ? root_dir_->path() : *root_dir_ / sub;
  }

  static test::TempDir* root_dir_;
  test::TempDir dir_;  // this test's outputs
};

test::TempDir* BenchmarkCommandTest::root_dir_ = nullptr;

// The numbers of a table row that starts with `name` (after it), or empty.
std::vector<double> RowNumbers(const std::string& table, const std::string& name) {
  std::vector<double> values;
  size_t at = 0;
  while ((at = table.find(name + " ", at)) != std::string::npos) {
    if (at == 0 || table[at - 1] == '\n') break;
    ++at;
  }
  if (at == std::string::npos) return values;
  const std::string line = table.substr(at + name.size(), table.find('\n', at) - at - name.size());
  const char* p = line.c_str();
  char* end = nullptr;
  for (double v = std::strtod(p, &end); end != p; v = std::strtod(p, &end)) {
    values.push_back(v);
    p = end;
  }
  return values;
}

TEST_F(BenchmarkCommandTest, RunsEachSequenceAndPoolsTheSegments) {
  std::string out;
  const std::string results = dir_ / "results";
  ASSERT_EQ(Stereovo("benchmark --dataset " + Root() +
                         " --sequences 06,90 --jobs 2 --lengths 10,20,30 --out " + results,
                     &out),
            0)
      << out;
  // One submission file per sequence, one pose per frame, and the same trajectory as a plain
  // `run` in the same mode (each sequence ran in its own process).
  const std::vector<Pose> est06 = ReadKittiPoses(results + "/06.txt");
  const std::vector<Pose> est90 = ReadKittiPoses(results + "/90.txt");
  ASSERT_EQ(est06.size(), 51u);
  ASSERT_EQ(est90.size(), 40u);
  EXPECT_EQ(PlainBaRun90(), test::ReadFile(results + "/90.txt"));
  nlohmann::ordered_json run06 = test::ReadJsonFile(results + "/06.json");  // the run reports
  EXPECT_EQ(run06["frames"], 51);
  EXPECT_EQ(run06["mode"], "ba");
  EXPECT_EQ(run06["output"], results + "/06.txt");
  EXPECT_EQ(test::ReadJsonFile(results + "/90.json")["frames"], 40);

  // Per-sequence rows and the pooled row match the metrics computed here.
  EvaluationOptions options;
  options.kitti.lengths_m = {10, 20, 30};
  const std::vector<TrajectoryEvaluation> ev = {
      EvaluateTrajectory(ReadKittiPoses(Root("poses/06.txt")), est06, options),
      EvaluateTrajectory(ReadKittiPoses(Root("poses/90.txt")), est90, options)};
  const std::vector<double> row06 = RowNumbers(out, "06");
  const std::vector<double> row90 = RowNumbers(out, "90");
  const std::vector<double> all = RowNumbers(out, "all");
  ASSERT_GE(row06.size(), 4u) << out;
  ASSERT_GE(row90.size(), 4u) << out;
  ASSERT_GE(all.size(), 2u) << out;
  EXPECT_EQ(row06[0], 51);
  EXPECT_EQ(row90[0], 40);
  EXPECT_NEAR(row06[2], ev[0].kitti.t_err_pct(), 1e-3);
  EXPECT_NEAR(row90[2], ev[1].kitti.t_err_pct(), 1e-3);
  const KittiMetricResult pooled = PoolKittiMetric(ev, options);
  EXPECT_EQ(pooled.segment_count(), ev[0].kitti.segment_count() + ev[1].kitti.segment_count());
  EXPECT_NEAR(all[0], pooled.t_err_pct(), 1e-3);
  EXPECT_NEAR(all[1], pooled.r_err_deg_per_100m(), 1e-4);
  // Pooled over segments: between the two sequences' own values.
  EXPECT_GT(all[0], std::min(row06[2], row90[2]));
  EXPECT_LT(all[0], std::max(row06[2], row90[2]));
  // benchmark.json: the same numbers, per sequence in the order given and pooled.
  nlohmann::ordered_json report = test::ReadJsonFile(results + "/benchmark.json");
  EXPECT_EQ(report["mode"], "ba");
  ASSERT_EQ(report["sequences"].size(), 2u) << report.dump(2);
  for (size_t i = 0; i < 2; ++i) {
    nlohmann::ordered_json entry = report["sequences"][i];
    EXPECT_EQ(entry["sequence"], i == 0 ? "06" : "90");
    EXPECT_EQ(entry["frames"], ev[i].frames);
    EXPECT_EQ(entry["segments"], ev[i].kitti.segment_count());
    EXPECT_NEAR(entry["t_err_pct"].get<double>(), ev[i].kitti.t_err_pct(), 1e-9);
    EXPECT_NEAR(entry["ate_rmse_m"].get<double>(), ev[i].ate.rmse_m, 1e-9);
    EXPECT_EQ(entry["per_length"].size(), 3u);
  }
  EXPECT_EQ(report["segments"], pooled.segment_count());
  EXPECT_NEAR(report["t_err_pct"].get<double>(), pooled.t_err_pct(), 1e-9);
  EXPECT_NEAR(report["r_err_deg_per_100m"].get<double>(), pooled.r_err_deg_per_100m(), 1e-9);
  // The clip's ground truth is flagged (frames 0-11 interpolated), the synthetic one is not.
  EXPECT_NE(out.find("06.txt: frames 0-11"), std::string::npos) << out;
  EXPECT_EQ(out.find("90.txt: frames"), std::string::npos) << out;
}

TEST_F(BenchmarkCommandTest, MissingSequenceIsBadInput) {
  std::string out;
  EXPECT_EQ(
      Stereovo("benchmark --dataset " + Root() + " --sequences 06-07 --out " + (dir_ / "results"),
               &out),
      2)
      << out;
  EXPECT_NE(out.find("sequences/07"), std::string::npos) << out;
  EXPECT_NE(out.find("does not exist"), std::string::npos) << out;
}

TEST_F(BenchmarkCommandTest, CompareWritesThreeVariantsTableJsonAndPlot) {
  std::string out;
  const std::string cmp = dir_ / "cmp";
  ASSERT_EQ(Stereovo("compare --sequence " + Root("sequences/90") + " --gt " +
                         Root("poses/90.txt") + " --lengths 10,20,30 --out " + cmp,
                     &out),
            0)
      << out;
  for (const char* variant : {"pnp", "ba", "ba_refine"}) {
    EXPECT_EQ(ReadKittiPoses(cmp + "/" + variant + ".txt").size(), 40u) << variant;
    EXPECT_EQ(RowNumbers(out, variant).size() >= 5, true) << variant << "\n" << out;
  }
  nlohmann::ordered_json report = test::ReadJsonFile(cmp + "/compare.json");
  EXPECT_EQ(report["sequence"], Root("sequences/90"));
  ASSERT_EQ(report["runs"].size(), 3u) << report.dump(2);
  const std::vector<std::string> variants = {"pnp", "ba", "ba_refine"};
  for (size_t i = 0; i < variants.size(); ++i) {
    nlohmann::ordered_json run = report["runs"][i];
    EXPECT_EQ(run["variant"], variants[i]);
    EXPECT_EQ(run["trajectory"], cmp + "/" + variants[i] + ".txt");
    EXPECT_EQ(run["frames"], 40);
    EXPECT_TRUE(run["ate_rmse_m"].is_number()) << run.dump(2);
    EXPECT_TRUE(run["t_err_pct"].is_number()) << run.dump(2);
    EXPECT_TRUE(run["backend"].is_object()) << run.dump(2);
    // Only the refined variant reports the offline refinement.
    EXPECT_EQ(run["backend"].contains("refine"), variants[i] == "ba_refine") << run.dump(2);
  }
  const std::string png = test::ReadFile(cmp + "/compare.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");
  // ba is the same trajectory as a plain run in ba mode.
  EXPECT_EQ(PlainBaRun90(), test::ReadFile(cmp + "/ba.txt"));
}

}  // namespace
}  // namespace stereovo
