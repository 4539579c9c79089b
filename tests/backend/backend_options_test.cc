#include <fstream>

#include <gtest/gtest.h>

#include "backend/odometry_config.h"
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
  EXPECT_EQ(window.bundle.max_iterations, 7);
  EXPECT_EQ(window.bundle.loss, RobustLoss::kCauchy);
  EXPECT_FALSE(window.bundle.use_alignment_residual);
  EXPECT_EQ(window.max_solver_time_s, 0.02);       // the default: 0
  EXPECT_EQ(window.bundle.chi2_threshold, 7.815);  // absent: default kept
  EXPECT_EQ(options.batch.bundle.max_iterations, 50);
}

// What the binary accepts: every key of the documented configuration, and no key of the
// pose-only refiner that was removed.
TEST(BackendOptions, BinaryAcceptsTheDocumentedKeysOnly) {
  EXPECT_NO_THROW(LoadOdometryOptions(test::SourceDir() + "/configs/kitti.yaml"));
  test::TempDir dir;
  std::ofstream(dir / "c.yaml") << "%YAML:1.0\nbackend:\n  pose_only:\n    rounds: 3\n";
  try {
    LoadOdometryOptions(dir / "c.yaml");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("backend.pose_only.rounds"), std::string::npos)
        << e.what();
  }
}

// features.pyramid and stereo.subpixel_method default to auto: the odometry makes them per
// mode; a value the configuration names is kept in either mode.
TEST(BackendOptions, AutoChoicesAreMadePerMode) {
  OdometryOptions options;
  EXPECT_EQ(options.frontend.features.pyramid, PyramidMethod::kAuto);
  EXPECT_EQ(options.frontend.stereo.subpixel_method, SubpixelMethod::kAuto);
  options.mode = OdometryMode::kPnp;
  OdometryOptions pnp = options.Resolved();
  EXPECT_EQ(pnp.frontend.features.pyramid, PyramidMethod::kDirect);
  EXPECT_EQ(pnp.frontend.stereo.subpixel_method, SubpixelMethod::kParabola);
  options.mode = OdometryMode::kBa;
  const OdometryOptions ba = options.Resolved();
  EXPECT_EQ(ba.frontend.features.pyramid, PyramidMethod::kCascade);
  EXPECT_EQ(ba.frontend.stereo.subpixel_method, SubpixelMethod::kAlign);

  test::TempDir dir;
  std::ofstream(dir / "c.yaml") << "%YAML:1.0\nodometry:\n  mode: pnp\nfeatures:\n"
                                   "  pyramid: cascade\nstereo:\n  subpixel_method: align\n";
  pnp = LoadOdometryOptions(dir / "c.yaml").Resolved();
  EXPECT_EQ(pnp.mode, OdometryMode::kPnp);
  EXPECT_EQ(pnp.frontend.features.pyramid, PyramidMethod::kCascade);
  EXPECT_EQ(pnp.frontend.stereo.subpixel_method, SubpixelMethod::kAlign);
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
