// The backend's part of the run report (BackendStatsToJson): the loops' block, with the second
// refinement pass only when it ran; the disparity offset's profile when it was measured.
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
  stats.loops.misclosure.median_m = 0.4;
  stats.loops.misclosure.max_m = 1.5;
  stats.loops.misclosure.max_deg = 0.8;
  stats.loops.misclosure.median_percent = 0.2;
  stats.loops.misclosure.max_percent = 0.6;
  stats.loops.misclosure.drift_bound_percent = 1.0;
  const nlohmann::ordered_json without = BackendStatsToJson(stats);
  EXPECT_EQ(without["refine"]["blocks"], 4);
  EXPECT_EQ(without["loops"]["accepted"], 5);
  EXPECT_EQ(without["loops"]["outcomes"]["few_matches"], 4);
  EXPECT_TRUE(without["loops"].contains("pose_graph"));
  const nlohmann::ordered_json& m = without["loops"]["misclosure"];
  EXPECT_EQ(m["median_m"], 0.4);
  EXPECT_EQ(m["max_m"], 1.5);
  EXPECT_EQ(m["max_deg"], 0.8);
  EXPECT_EQ(m["median_percent_of_path"], 0.2);
  EXPECT_EQ(m["max_percent_of_path"], 0.6);
  EXPECT_EQ(m["drift_bound_percent"], 1.0);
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

TEST(BackendReport, NoMisclosureWithoutAcceptedLoops) {
  BackendStats stats;
  stats.loops.ran = true;
  stats.loops.candidates = 3;
  stats.loops.outcomes[static_cast<size_t>(LoopRejection::kFewMatches)] = 3;
  const nlohmann::ordered_json j = BackendStatsToJson(stats);
  EXPECT_EQ(j["loops"]["accepted"], 0);
  EXPECT_FALSE(j["loops"].contains("misclosure"));
}

TEST(BackendReport, TheOffsetProfileWhenMeasured) {
  BackendStats stats;
  stats.disparity_offset.estimated = true;
  stats.disparity_offset.px = -0.2;
  EXPECT_FALSE(BackendStatsToJson(stats).contains("disparity_offset_row_profile"));
  OffsetBand read;
  read.begin_px = 0;
  read.end_px = 188;
  read.estimated = true;
  read.px = 0.3;
  read.sigma_px = 0.05;
  read.windows = 7;
  OffsetBand unread;
  unread.begin_px = 188;
  unread.end_px = 376;
  stats.disparity_offset.row_profile = {read, unread};
  const nlohmann::ordered_json j = BackendStatsToJson(stats);
  ASSERT_EQ(j["disparity_offset_row_profile"].size(), 2u);
  EXPECT_FALSE(j.contains("disparity_offset_column_profile"));
  const nlohmann::ordered_json& first = j["disparity_offset_row_profile"][0];
  EXPECT_EQ(first["begin_px"], 0);
  EXPECT_EQ(first["end_px"], 188);
  EXPECT_EQ(first["px"], 0.3);
  EXPECT_EQ(first["sigma_px"], 0.05);
  EXPECT_EQ(first["windows"], 7);
  const nlohmann::ordered_json& second = j["disparity_offset_row_profile"][1];
  EXPECT_TRUE(second["px"].is_null());
  EXPECT_TRUE(second["sigma_px"].is_null());
  EXPECT_EQ(second["windows"], 0);
}

}  // namespace
}  // namespace stereovo
