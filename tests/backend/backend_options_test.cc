#include <fstream>

#include <gtest/gtest.h>

#include "backend/odometry_config.h"
#include "backend/pose_only_refiner.h"
#include "core/io/config_reader.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

TEST(BackendOptions, ReadFromYaml) {
  test::TempDir dir;
  std::ofstream(dir / "c.yaml") << "%YAML:1.0\n"
                                   "backend:\n"
                                   "  max_iterations: 7\n"
                                   "  loss: cauchy\n"
                                   "  use_alignment_residual: false\n"
                                   "  max_solver_time_s: 0.02\n"
                                   "  batch:\n"
                                   "    max_iterations: 50\n";
  const OdometryOptions options = LoadOdometryOptions(dir / "c.yaml");
  const WindowOptimizerOptions& window = options.optimizer;
  EXPECT_EQ(window.max_iterations, 7);
  EXPECT_EQ(window.loss, RobustLoss::kCauchy);
  EXPECT_FALSE(window.use_alignment_residual);  // the odometry's default: true
  EXPECT_EQ(window.max_solver_time_s, 0.02);    // the odometry's default: 0
  EXPECT_EQ(window.chi2_threshold, 7.815);      // absent: default kept
  EXPECT_EQ(options.batch.max_iterations, 50);
}

TEST(BackendOptions, PoseOnlyReadFromYaml) {
  test::TempDir dir;
  std::ofstream(dir / "c.yaml") << "%YAML:1.0\nbackend:\n  pose_only:\n    rounds: 3\n";
  ConfigReader config = ConfigReader::FromFile(dir / "c.yaml");
  PoseOnlyOptions pose_only;
  pose_only.Read(&config);
  EXPECT_NO_THROW(config.RejectUnknownKeys());
  EXPECT_EQ(pose_only.rounds, 3);
}

TEST(BackendOptions, ReadRejectsInvalidValuesByKey) {
  test::TempDir dir;
  std::ofstream(dir / "c.yaml") << "%YAML:1.0\nbackend:\n  outlier_rounds: -2\n";
  try {
    LoadOdometryOptions(dir / "c.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("backend.outlier_rounds"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereovo
