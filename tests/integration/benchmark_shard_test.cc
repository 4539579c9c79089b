// `stereovo benchmark --shard K/N` and `--merge`: a dataset root of the shared KITTI clip (06,
// linked, not copied) and two short synthetic drives (91, 92), run whole and in two shards; the
// merged shards must give the whole run's files, table and report.
#include <filesystem>
#include <string>
#include <tuple>
#include <vector>

#include <gtest/gtest.h>

#include "clip_util.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kSequences = {"06", "91", "92"};

class BenchmarkShardTest : public ::testing::Test {
 protected:
  // ROOT/sequences/06 and ROOT/poses/06.txt link to the shared clip (51 frames).
  static void SetUpTestSuite() {
    root_dir_ = new test::TempDir();
    test::LinkClipIntoDatasetRoot(root_dir_->path());
  }
  // Adds 91 (36 frames) and 92 (30 frames), synthetic drives with their ground truth, at half
  // the KITTI image size to keep the test quick.
  static void AddSyntheticSequences() {
    for (const auto& [name, frames, seed] : {std::tuple{"91", 36, 3}, std::tuple{"92", 30, 4}}) {
      SyntheticSequenceOptions synth;
      synth.frames = frames;
      synth.world.seed = seed;
      synth.name = name;
      synth.camera.width = 620;
      synth.camera.height = 188;
      synth.camera.fx = synth.camera.fy = 0.5 * synth.camera.fx;
      synth.camera.cx = 310.0;
      synth.camera.cy = 94.0;
      WriteSyntheticSequence(root_dir_->path(), synth);
    }
  }
  static void TearDownTestSuite() {
    delete root_dir_;
    root_dir_ = nullptr;
  }
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(test::SharedDataDir() + "/kitti/poses/06.txt");
  }

  // Runs stereovo; `out` gets stdout, `err` stderr.
  int Stereovo(const std::string& args, std::string* out, std::string* err) {
    const std::string err_file = dir_ / "stderr.txt";
    const int status =
        test::RunShell("(" + test::StereovoBinary() + " " + args + " 2>" + err_file + ")", out);
    *err = test::ReadFile(err_file);
    return status;
  }
  // `benchmark` of `sequences` in ba mode with short segment lengths, plus `extra`.
  int Benchmark(const std::string& sequences, const std::string& extra, std::string* out,
                std::string* err) {
    return Stereovo("benchmark --dataset " + root_dir_->path() + " --sequences " + sequences +
                        " --mode ba --jobs 2 --lengths 10,20,30 " + extra,
                    out, err);
  }

  static test::TempDir* root_dir_;
  test::TempDir dir_;  // this test's outputs
};

test::TempDir* BenchmarkShardTest::root_dir_ = nullptr;

TEST_F(BenchmarkShardTest, MergedShardsGiveTheUnshardedResult) {
  AddSyntheticSequences();
  std::string whole_out, out, err;
  ASSERT_EQ(Benchmark("06,91,92", "--out " + (dir_ / "whole"), &whole_out, &err), 0)
      << whole_out << err;
  // By frames, longest first to the least-loaded shard: 06 (51) to shard 1, 91 (36) and 92 (30)
  // to shard 2.
  ASSERT_EQ(Benchmark("06,91,92", "--shard 1/2 --out " + (dir_ / "s1"), &out, &err), 0)
      << out << err;
  ASSERT_EQ(Benchmark("06,91,92", "--shard 2/2 --out " + (dir_ / "s2"), &out, &err), 0)
      << out << err;
  EXPECT_NE(out.find("shard 2/2"), std::string::npos) << out;
  const nlohmann::ordered_json s1 = test::ReadJsonFile(dir_ / "s1/shard.json");
  const nlohmann::ordered_json s2 = test::ReadJsonFile(dir_ / "s2/shard.json");
  EXPECT_EQ(s1["shard"], 1);
  EXPECT_EQ(s1["shards"], 2);
  EXPECT_EQ(s1["mode"], "ba");
  EXPECT_EQ(s1["sequences"], kSequences);
  EXPECT_EQ(s1["lengths_m"], (std::vector<double>{10, 20, 30}));
  EXPECT_EQ(s1["ran"], std::vector<std::string>{"06"});
  EXPECT_EQ(s2["ran"], (std::vector<std::string>{"91", "92"}));
  EXPECT_TRUE(fs::is_regular_file(dir_ / "s2/91.result.json"));
  EXPECT_FALSE(fs::exists(dir_ / "s2/06.txt"));
  EXPECT_FALSE(fs::exists(dir_ / "s1/benchmark.json"));  // a part is not the benchmark

  std::string merged_out;
  ASSERT_EQ(Stereovo("benchmark --merge " + (dir_ / "s1") + "," + (dir_ / "s2") + " --out " +
                         (dir_ / "merged"),
                     &merged_out, &err),
            0)
      << merged_out << err;
  // The same table on stdout, row for row (the rows of all three sequences and the pooled one).
  EXPECT_EQ(merged_out, whole_out);
  for (const char* row : {"06 ", "91 ", "92 ", "all "}) {
    EXPECT_NE(whole_out.find("\n" + std::string(row)), std::string::npos) << row << "\n"
                                                                          << whole_out;
  }
  // Byte-identical submission files, results, manifest and benchmark.json; the run reports are
  // copied (they hold timings and paths, so they are not compared).
  for (const std::string& n : kSequences) {
    const std::string txt = test::ReadFile(dir_ / ("whole/" + n + ".txt"));
    EXPECT_FALSE(txt.empty()) << n;
    EXPECT_EQ(test::ReadFile(dir_ / ("merged/" + n + ".txt")), txt) << n;
    EXPECT_EQ(test::ReadFile(dir_ / ("merged/" + n + ".result.json")),
              test::ReadFile(dir_ / ("whole/" + n + ".result.json")))
        << n;
    EXPECT_EQ(test::ReadJsonFile(dir_ / ("merged/" + n + ".json"))["frames"],
              test::ReadJsonFile(dir_ / ("whole/" + n + ".json"))["frames"])
        << n;
  }
  const std::string report = test::ReadFile(dir_ / "whole/benchmark.json");
  EXPECT_EQ(test::ReadFile(dir_ / "merged/benchmark.json"), report);
  EXPECT_EQ(test::ReadJsonFile(dir_ / "whole/benchmark.json")["sequences"].size(), 3u) << report;
  EXPECT_EQ(test::ReadFile(dir_ / "merged/shard.json"), test::ReadFile(dir_ / "whole/shard.json"));

  // A missing shard: the sequences it holds are named.
  EXPECT_EQ(Stereovo("benchmark --merge " + (dir_ / "s1") + " --out " + (dir_ / "m2"), &out, &err),
            2)
      << out << err;
  EXPECT_NE(err.find("91, 92"), std::string::npos) << err;
  EXPECT_NE(err.find("missing"), std::string::npos) << err;
  // The same shard twice: the sequence and the folder are named.
  EXPECT_EQ(Stereovo("benchmark --merge " + (dir_ / "s1") + "," + (dir_ / "s2") + "," +
                         (dir_ / "s1") + " --out " + (dir_ / "m3"),
                     &out, &err),
            2)
      << out << err;
  EXPECT_NE(err.find("sequence 06"), std::string::npos) << err;
  EXPECT_NE(err.find(dir_ / "s1"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir_ / "m3/benchmark.json"));
  // A result file that does not match its manifest is named.
  fs::remove(dir_ / "s2/92.result.json");
  EXPECT_EQ(Stereovo("benchmark --merge " + (dir_ / "s1") + "," + (dir_ / "s2") + " --out " +
                         (dir_ / "m4"),
                     &out, &err),
            2)
      << out << err;
  EXPECT_NE(err.find("92.result.json"), std::string::npos) << err;
}

TEST_F(BenchmarkShardTest, ShardWithoutSequencesWritesAnEmptyResult) {
  std::string out, err;
  // Two shards of one sequence: the second is empty and runs nothing.
  ASSERT_EQ(Benchmark("06", "--shard 2/2 --out " + (dir_ / "s2"), &out, &err), 0) << out << err;
  const nlohmann::ordered_json manifest = test::ReadJsonFile(dir_ / "s2/shard.json");
  EXPECT_EQ(manifest["shard"], 2);
  EXPECT_EQ(manifest["shards"], 2);
  EXPECT_EQ(manifest["sequences"], std::vector<std::string>{"06"});
  EXPECT_TRUE(manifest["ran"].is_array() && manifest["ran"].empty()) << manifest.dump();
  EXPECT_EQ(err.find("started"), std::string::npos) << err;
  EXPECT_NE(out.find("shard 2/2: 0 of 1 sequences"), std::string::npos) << out;
  EXPECT_FALSE(fs::exists(dir_ / "s2/benchmark.json"));
}

TEST_F(BenchmarkShardTest, MergeChecksThatTheShardsBelongTogether) {
  // Empty shards (2/2 and 3/3 of one sequence) run nothing, which keeps this quick.
  std::string out, err;
  ASSERT_EQ(Benchmark("06", "--shard 2/2 --out " + (dir_ / "a"), &out, &err), 0) << err;
  ASSERT_EQ(Stereovo("benchmark --dataset " + root_dir_->path() +
                         " --sequences 06 --mode pnp --lengths 10,20,30 --shard 2/2 --out " +
                         (dir_ / "pnp"),
                     &out, &err),
            0)
      << err;
  ASSERT_EQ(Benchmark("06", "--shard 3/3 --out " + (dir_ / "three"), &out, &err), 0) << err;
  ASSERT_EQ(Stereovo("benchmark --dataset " + root_dir_->path() +
                         " --sequences 06 --mode ba --shard 2/2 --out " + (dir_ / "lengths"),
                     &out, &err),
            0)
      << err;
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"pnp", "mode"}, {"three", "shards"}, {"lengths", "lengths"}, {"nowhere", "shard.json"}};
  for (const auto& [other, named] : cases) {
    EXPECT_EQ(Stereovo("benchmark --merge " + (dir_ / "a") + "," + (dir_ / other) + " --out " +
                           (dir_ / "m"),
                       &out, &err),
              2)
        << other << "\n"
        << err;
    EXPECT_NE(err.find(named), std::string::npos) << other << "\n" << err;
    EXPECT_EQ(err.find('\n'), err.size() - 1) << "expected one line:\n" << err;
  }
  // The output folder may not be one of the shards.
  EXPECT_EQ(Stereovo("benchmark --merge " + (dir_ / "a") + " --out " + (dir_ / "a"), &out, &err),
            2);
  EXPECT_NE(err.find("--out"), std::string::npos) << err;
}

}  // namespace
}  // namespace stereovo
