#include "apps/benchmark_results.h"

#include <cmath>
#include <cstring>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/eval/evaluation_json.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

using nlohmann::ordered_json;

void Write(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

class BenchmarkResultsTest : public ::testing::Test {
 protected:
  BenchmarkResultsTest() {
    options_.kitti.lengths_m = {10, 20};
    a_ = EvaluateTrajectory(test::StraightDrive(60, 1.0), test::StraightDrive(60, 1.013), options_);
    b_ = EvaluateTrajectory(test::StraightDrive(40, 1.0), test::StraightDrive(40, 0.991), options_);
  }
  // Writes the result of `sequence` and reads it back.
  SequenceResult RoundTrip(const std::string& sequence, int status, bool gt,
                           const TrajectoryEvaluation* ev) {
    const std::string path = ResultFile(dir_.path(), sequence);
    Write(path, JsonReportText(SequenceResultToJson(sequence, status, gt, ev)));
    return ReadSequenceResult(path, sequence);
  }

  EvaluationOptions options_;
  TrajectoryEvaluation a_, b_;
  test::TempDir dir_;
};

TEST_F(BenchmarkResultsTest, ResultFileRoundTrip) {
  const SequenceResult r = RoundTrip("00", 0, true, &a_);
  EXPECT_EQ(r.sequence, "00");
  EXPECT_EQ(r.exit_status, 0);
  EXPECT_TRUE(r.has_ground_truth);
  EXPECT_EQ(r.evaluation, ordered_json::parse(JsonReportText(EvaluationToJson(a_))));
  ASSERT_EQ(r.segments.size(), a_.kitti.segments.size());
  for (size_t i = 0; i < r.segments.size(); ++i) {
    EXPECT_EQ(r.segments[i].first_frame, a_.kitti.segments[i].first_frame);
    EXPECT_EQ(std::memcmp(&r.segments[i].t_err, &a_.kitti.segments[i].t_err, sizeof(double)), 0);
  }
  const SequenceResult failed = RoundTrip("01", 3, true, nullptr);
  EXPECT_EQ(failed.exit_status, 3);
  EXPECT_TRUE(failed.evaluation.is_null());
  EXPECT_TRUE(failed.segments.empty());
  EXPECT_EQ(test::JsonKeys(test::ReadJsonFile(ResultFile(dir_.path(), "01"))),
            (std::vector<std::string>{"sequence", "exit_status", "ground_truth", "evaluation",
                                      "kitti_segments"}));
}

TEST_F(BenchmarkResultsTest, BadResultFilesAreNamed) {
  const std::string path = dir_ / "x.result.json";
  auto message = [&](const std::string& text, const std::string& sequence) {
    Write(path, text);
    try {
      ReadSequenceResult(path, sequence);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string good = JsonReportText(SequenceResultToJson("07", 0, true, &a_));
  EXPECT_EQ(message(good, "07"), "no error");
  EXPECT_NE(message(good, "08").find("holds sequence '07', expected '08'"), std::string::npos);
  EXPECT_NE(message("[]", "07").find(path), std::string::npos);
  ordered_json j = ordered_json::parse(good);
  j.erase("exit_status");
  EXPECT_NE(message(j.dump(), "07").find("'exit_status' missing"), std::string::npos);
  j = ordered_json::parse(good);
  j["kitti_segments"][0]["r_err"] = "x";
  EXPECT_NE(message(j.dump(), "07").find("kitti_segments': [0].r_err: expected a number"),
            std::string::npos)
      << message(j.dump(), "07");
  j = ordered_json::parse(good);
  j["evaluation"] = nullptr;  // a successful run with ground truth has an evaluation
  EXPECT_NE(message(j.dump(), "07").find("'evaluation': expected an object"), std::string::npos);
}

TEST_F(BenchmarkResultsTest, ManifestRoundTrip) {
  ShardManifest m;
  m.shard = {2, 3};
  m.mode = "pnp";
  m.sequences = {"00", "01", "02"};
  m.lengths_m = {10.0, 0.1 + 0.2};
  m.ran = {"01"};
  Write(ManifestFile(dir_.path()), JsonReportText(ShardManifestToJson(m)));
  const ShardManifest back = ReadShardManifest(dir_.path());
  EXPECT_EQ(back.shard.index, 2);
  EXPECT_EQ(back.shard.count, 3);
  EXPECT_EQ(back.mode, "pnp");
  EXPECT_EQ(back.sequences, m.sequences);
  EXPECT_EQ(back.lengths_m, m.lengths_m);  // exactly
  EXPECT_EQ(back.ran, m.ran);
  Write(ManifestFile(dir_.path()), R"({"shard": 4, "shards": 3})");
  EXPECT_THROW(ReadShardManifest(dir_.path()), InputError);
}

TEST_F(BenchmarkResultsTest, TableAndReportPoolTheSegments) {
  const std::vector<SequenceResult> results = {
      RoundTrip("00", 0, true, &a_), RoundTrip("01", 2, true, nullptr),
      RoundTrip("02", 0, false, nullptr), RoundTrip("03", 0, true, &b_)};
  const BenchmarkSummary s = SummarizeBenchmark(results, "ba", options_.kitti, "OUT", "all");
  EXPECT_FALSE(s.all_ok);
  const KittiMetricResult pooled = PoolKittiMetric({a_, b_}, options_);
  char all[128];
  std::snprintf(all, sizeof(all), "%-6s %7s %10s %9.3f %12.4f   (%d segments pooled)\n", "all", "",
                "", pooled.t_err_pct(), pooled.r_err_deg_per_100m(), pooled.segment_count());
  EXPECT_NE(s.table.find("\n01     failed (exit status 2)\n"), std::string::npos) << s.table;
  EXPECT_NE(s.table.find("\n02     OUT/02.txt written (no ground truth)\n"), std::string::npos)
      << s.table;
  EXPECT_NE(s.table.find(std::string("\n") + all), std::string::npos) << s.table << all;
  EXPECT_EQ(s.report["mode"], "ba");
  ASSERT_EQ(s.report["sequences"].size(), 2u);
  EXPECT_EQ(s.report["sequences"][1]["sequence"], "03");
  EXPECT_EQ(s.report["segments"], pooled.segment_count());
  EXPECT_EQ(s.report["t_err_pct"].get<double>(), pooled.t_err_pct());
  EXPECT_EQ(s.report["r_err_deg_per_100m"].get<double>(), pooled.r_err_deg_per_100m());
  // Nothing evaluated: no pooled row or numbers.
  const BenchmarkSummary none = SummarizeBenchmark({}, "ba", options_.kitti, "OUT", "shard");
  EXPECT_TRUE(none.all_ok);
  EXPECT_EQ(none.table.find("shard"), std::string::npos) << none.table;
  EXPECT_FALSE(none.report.contains("segments"));
}

}  // namespace
}  // namespace stereovo
