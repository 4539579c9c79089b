// The progress line of apps/sequence_runner.h names the batch refinement's count only when the
// refinement runs (mode ba with refine).
#include <string>

#include <gtest/gtest.h>

#include "apps/sequence_runner.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

std::string LineFor(OdometryMode mode, bool refine, bool tty) {
  OdometryOptions options;
  options.mode = mode;
  options.refine = refine;
  const Odometry odometry(test::TestCamera(), options);
  return ProgressLine("seq", 100, 250, 20.0, odometry, tty);
}

TEST(ProgressLine, CountsRefinedKeyframesOnlyWhenTheRefinementRuns) {
  EXPECT_EQ(LineFor(OdometryMode::kBa, true, false),
            "seq [100/250] 20.0 fps, keyframes 0, lost 0, refined 0\n");
  EXPECT_EQ(LineFor(OdometryMode::kBa, false, false),
            "seq [100/250] 20.0 fps, keyframes 0, lost 0\n");
  // pnp has no batch refinement, whatever options.refine says.
  EXPECT_EQ(LineFor(OdometryMode::kPnp, true, false),
            "seq [100/250] 20.0 fps, keyframes 0, lost 0\n");
}

TEST(ProgressLine, OnATerminalRewritesItself) {
  EXPECT_EQ(LineFor(OdometryMode::kPnp, false, true),
            "\rseq [  100/  250]   20.0 fps, keyframes 0, lost 0");
}

}  // namespace
}  // namespace stereovo
