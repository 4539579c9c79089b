// `stereovo demo` end to end on a 10-frame synthetic drive, with configs/accurate.yaml, whose
// odometry.refine applies to the ba run and not to the pnp run.
#include <string>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

TEST(DemoCommand, RendersRunsBothModesAndReports) {
  test::TempDir dir;
  const std::string accurate = test::SourceDir() + "/configs/accurate.yaml";
  const std::string out_dir = dir / "demo";
  std::string out;
  std::string err;
  const std::string command =
      test::StereovoBinary() + " demo --frames 10 --config " + accurate + " --output " + out_dir;
  ASSERT_EQ(test::RunShell("(" + command + " 2>" + (dir / "err.txt") + ")", &out), 0) << out;
  test::RunShell("cat " + dir / "err.txt", &err);
  // Once, for the pnp run: the ba run applies the refinement.
  const std::string note = "note: odometry.refine of " + accurate + " is not applied in mode pnp";
  ASSERT_NE(err.find(note), std::string::npos) << err;
  EXPECT_EQ(err.find("note:", err.find(note) + 1), std::string::npos) << err;
  // The table: a header, then one row per mode.
  EXPECT_NE(out.find("\nmode   frames     fps   t_err %        r_err     ATE m   drift %  lost\n"),
            std::string::npos)
      << out;
  const nlohmann::ordered_json report = test::ReadJsonFile(out_dir + "/report.json");
  ASSERT_EQ(report["runs"].size(), 2u) << report.dump(2);
  for (const char* mode : {"pnp", "ba"}) {
    EXPECT_NE(out.find(std::string("\n") + mode + " "), std::string::npos) << mode << "\n" << out;
    EXPECT_EQ(ReadKittiPoses(out_dir + "/" + mode + ".txt").size(), 10u) << mode;
  }
  EXPECT_EQ(report["runs"][0]["mode"], "pnp");
  EXPECT_EQ(report["runs"][1]["mode"], "ba");
  EXPECT_EQ(report["runs"][1]["frames"], 10);
}

}  // namespace
}  // namespace stereovo
