// The backend's part of the run report (BackendStatsToJson): the loops' block, with the second
// refinement pass only when it ran.
#include <gtest/gtest.h>

#include "apps/sequence_runner.h"

namespace stereovo {
namespace {

TEST(BackendReport, TheLoopsRefinementIsReportedWhenItRan) {
  BackendStats stats;
  stats.refined = true;
  stats.refine.blocks = 4;
  stats.loops.ran = true;
  stats.loops.keyframes = 600;
  stats.loops.candidates = 9;
  stats.loops.outcomes[static_cast<size_t>(LoopRejection::kNone)] = 5;
  stats.loops.outcomes[static_cast<size_t>(LoopRejection::kFewMatches)] = 4;
  stats.loops.corrected = true;
  stats.loops.graph.usable = true;
  const nlohmann::ordered_json without = BackendStatsToJson(stats);
  EXPECT_EQ(without["refine"]["blocks"], 4);
  EXPECT_EQ(without["loops"]["accepted"], 5);
  EXPECT_EQ(without["loops"]["outcomes"]["few_matches"], 4);
  EXPECT_TRUE(without["loops"].contains("pose_graph"));
  EXPECT_FALSE(without["loops"].contains("refinement"));

  stats.loops_refine.blocks = 5;
  stats.loops_refine.keyframes = 600;
  stats.loops_refine.shared_landmarks = 1234;
  stats.loops_refine.seconds = 2.5;
  const nlohmann::ordered_json with = BackendStatsToJson(stats);
  const nlohmann::ordered_json& r = with["loops"]["refinement"];
  EXPECT_EQ(r["blocks"], 5);
  EXPECT_EQ(r["keyframes"], 600);
  EXPECT_EQ(r["shared_landmarks"], 1234);
  EXPECT_EQ(r["seconds"], 2.5);
  EXPECT_EQ(with["refine"], without["refine"]);  // the first pass's own
}

}  // namespace
}  // namespace stereovo
