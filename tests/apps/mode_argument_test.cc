#include "apps/mode_argument.h"

#include <optional>
#include <string>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

// Options as a configuration file would give them.
OdometryOptions Configured(OdometryMode mode, bool refine) {
  OdometryOptions options;
  options.mode = mode;
  options.refine = refine;
  return options;
}

std::string ErrorOf(std::optional<OdometryMode> mode, bool refine_flag, OdometryOptions options) {
  try {
    SelectOdometryMode(mode, refine_flag, "cfg.yaml", /*quiet=*/true, &options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(SelectOdometryMode, TheCommandLinesModeWinsAndRefineFlagTurnsTheRefinementOn) {
  OdometryOptions options = Configured(OdometryMode::kBa, false);
  SelectOdometryMode(OdometryMode::kPnp, false, "", true, &options);
  EXPECT_EQ(options.mode, OdometryMode::kPnp);
  EXPECT_FALSE(options.refine);
  options = Configured(OdometryMode::kPnp, false);
  SelectOdometryMode(OdometryMode::kBa, true, "", true, &options);
  EXPECT_EQ(options.mode, OdometryMode::kBa);
  EXPECT_TRUE(options.refine);
  // No --mode: the configuration's.
  options = Configured(OdometryMode::kBa, true);
  SelectOdometryMode(std::nullopt, false, "cfg.yaml", true, &options);
  EXPECT_EQ(options.mode, OdometryMode::kBa);
  EXPECT_TRUE(options.refine);
}

TEST(SelectOdometryMode, AnExplicitRefineOutsideBaIsAnError) {
  EXPECT_EQ(ErrorOf(OdometryMode::kPnp, true, Configured(OdometryMode::kBa, false)),
            "--refine needs --mode ba");
  // The mode from the configuration: the message says where pnp comes from.
  EXPECT_EQ(ErrorOf(std::nullopt, true, Configured(OdometryMode::kPnp, false)),
            "--refine needs --mode ba (cfg.yaml sets odometry.mode pnp)");
}

// configs/accurate.yaml sets odometry.refine; `run --config accurate.yaml --mode pnp` runs pnp
// without it and says so, naming the key and the file.
TEST(SelectOdometryMode, TheConfigurationsRefineIsNotAppliedToPnpFromTheCommandLine) {
  OdometryOptions options = Configured(OdometryMode::kBa, true);
  testing::internal::CaptureStderr();
  SelectOdometryMode(OdometryMode::kPnp, false, "cfg.yaml", /*quiet=*/false, &options);
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_EQ(options.mode, OdometryMode::kPnp);
  EXPECT_FALSE(options.refine);
  EXPECT_EQ(err,
            "note: odometry.refine of cfg.yaml is not applied in mode pnp (the batch refinement "
            "runs in ba only)\n");
  // Quiet: the same options, no note.
  options = Configured(OdometryMode::kBa, true);
  testing::internal::CaptureStderr();
  SelectOdometryMode(OdometryMode::kPnp, false, "cfg.yaml", /*quiet=*/true, &options);
  EXPECT_EQ(testing::internal::GetCapturedStderr(), "");
  EXPECT_FALSE(options.refine);
}

TEST(SelectOdometryMode, AConfigurationWithRefineAndPnpContradictsItself) {
  EXPECT_EQ(ErrorOf(std::nullopt, false, Configured(OdometryMode::kPnp, true)),
            "cfg.yaml: odometry.refine: true needs odometry.mode ba, the file sets pnp");
}

}  // namespace
}  // namespace stereovo
