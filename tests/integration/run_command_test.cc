// `stereovo run` with a configuration file that asks for the batch refinement
// (configs/accurate.yaml sets odometry.refine: true), on 5 frames of the shared KITTI clip.
#include <string>

#include <gtest/gtest.h>

#include "clip_util.h"
#include "core/io/loop_file.h"
#include "test_support.h"

namespace stereovo {
namespace {

class RunModeTest : public ::testing::Test {
 protected:
  void SetUp() override { STEREOVO_REQUIRE_SHARED_DATA(test::ClipDir()); }

  // Runs frames 0-4 of the clip; returns the status, fills stderr.
  int Run(const std::string& args, std::string* err) const {
    return test::RunShell("(" + test::StereovoBinary() + " run --sequence " + test::ClipDir() +
                              " --last 4 --output " + (dir_ / "out.txt") + " --report " +
                              (dir_ / "out.json") + " " + args + " 2>&1 >/dev/null)",
                          err);
  }

  test::TempDir dir_;
};

// --mode pnp on the command line with a configuration's odometry.refine: pnp runs without the
// refinement and a note names the key and the file.
TEST_F(RunModeTest, ConfigurationsRefineIsNotAppliedToPnp) {
  const std::string accurate = test::SourceDir() + "/configs/accurate.yaml";
  std::string err;
  ASSERT_EQ(Run("--config " + accurate + " --mode pnp", &err), 0) << err;
  EXPECT_NE(err.find("note: odometry.refine of " + accurate + " is not applied in mode pnp"),
            std::string::npos)
      << err;
  const nlohmann::ordered_json report = test::ReadJsonFile(dir_ / "out.json");
  EXPECT_EQ(report["mode"], "pnp");
  EXPECT_EQ(report["refine"], false);
  EXPECT_EQ(report["frames"], 5);
  // In ba the configuration's refinement runs.
  ASSERT_EQ(Run("--config " + accurate + " --mode ba --quiet", &err), 0) << err;
  EXPECT_EQ(err, "");
  EXPECT_EQ(test::ReadJsonFile(dir_ / "out.json")["refine"], true);
}

// An explicit --refine with pnp stays an error, as does a file that sets both refine and pnp.
TEST_F(RunModeTest, RefineWithPnpIsAnErrorWhenAskedFor) {
  const std::string accurate = test::SourceDir() + "/configs/accurate.yaml";
  std::string err;
  EXPECT_EQ(Run("--config " + accurate + " --mode pnp --refine", &err), 2) << err;
  EXPECT_EQ(err, "stereovo run: error: --refine needs --mode ba\n");
  const std::string both = dir_ / "both.yaml";
  test::WriteTextFile(both, "%YAML:1.0\nodometry:\n  mode: pnp\n  refine: true\n");
  EXPECT_EQ(Run("--config " + both, &err), 2) << err;
  EXPECT_EQ(err, "stereovo run: error: " + both +
                     ": odometry.refine: true needs odometry.mode ba, the file sets pnp\n");
}

// --loops closes loops in the refinement: it needs --refine, and --loops-file needs --loops; a
// drive that never revisits a place writes a loops file without loops and reports the search.
TEST_F(RunModeTest, LoopsNeedTheRefinementAndWriteTheirFile) {
  std::string err;
  EXPECT_EQ(Run("--mode ba --loops", &err), 2) << err;
  EXPECT_EQ(err, "stereovo run: error: --loops needs --refine (the loops are closed there)\n");
  EXPECT_EQ(Run("--mode ba --refine --loops-file " + (dir_ / "l.txt"), &err), 2) << err;
  EXPECT_EQ(err, "stereovo run: error: --loops-file needs --loops (or loops.enable: true)\n");
  const std::string loops_only = dir_ / "loops.yaml";
  test::WriteTextFile(loops_only, "%YAML:1.0\nloops:\n  enable: true\n");
  EXPECT_EQ(Run("--mode ba --config " + loops_only, &err), 2) << err;
  EXPECT_EQ(err, "stereovo run: error: " + loops_only +
                     ": loops.enable: true needs the offline refinement (odometry.refine: true or "
                     "--refine)\n");

  ASSERT_EQ(Run("--mode ba --refine --loops --quiet", &err), 0) << err;
  EXPECT_TRUE(ReadLoopFile(dir_ / "out.loops.txt").empty());
  const nlohmann::ordered_json report = test::ReadJsonFile(dir_ / "out.json");
  EXPECT_EQ(report["loops_file"], dir_ / "out.loops.txt");
  const nlohmann::ordered_json& loops = report["backend"]["loops"];
  EXPECT_EQ(loops["keyframes"], 5);
  EXPECT_EQ(loops["candidates"], 0);
  EXPECT_EQ(loops["accepted"], 0);
  EXPECT_EQ(loops["corrected"], false);
  // The loops are closed after the refinement: without any, its trajectory is unchanged.
  ASSERT_EQ(test::RunShell("cp " + (dir_ / "out.txt") + " " + (dir_ / "loops.txt"), &err), 0);
  ASSERT_EQ(Run("--mode ba --refine --quiet", &err), 0) << err;
  EXPECT_EQ(test::RunShell("cmp " + (dir_ / "out.txt") + " " + (dir_ / "loops.txt"), &err), 0)
      << err;
}

}  // namespace
}  // namespace stereovo
