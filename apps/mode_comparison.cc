#include "apps/mode_comparison.h"

#include <cstdio>

#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_plot.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

void PrintHeader(const ComparisonTable& table) {
  std::printf("%-*s", table.name_width, table.name_title);
  for (const ComparisonTable::Column& c : table.columns) std::printf(" %*s", c.width, c.title);
  std::printf("\n");
}

void PrintRow(const ComparisonTable& table, const ComparedRun& run) {
  std::printf("%-*s", table.name_width, run.name.c_str());
  for (const ComparisonTable::Column& c : table.columns) {
    std::printf(" %*.*f", c.width, c.decimals, c.value(run));
  }
  std::printf("\n");
}

}  // namespace

std::vector<ComparedRun> RunComparison(const StereoSequence& sequence,
                                       const std::vector<ComparedMode>& modes, RunSettings settings,
                                       const RunGroundTruth& gt,
                                       const EvaluationOptions& eval_options,
                                       const ComparisonTable& table, const std::string& out_dir,
                                       int* interrupted_by) {
  *interrupted_by = 0;
  std::vector<ComparedRun> runs;
  PrintHeader(table);
  for (const ComparedMode& mode : modes) {
    settings.label = mode.name;
    ComparedRun r;
    r.name = mode.name;
    r.run = RunOdometry(sequence, mode.options, settings);
    if (r.run.interrupted_by != 0) {
      *interrupted_by = r.run.interrupted_by;
      break;
    }
    if (!r.run.failure.empty()) throw InputError(r.run.failure);
    r.trajectory_path = out_dir + "/" + mode.name + ".txt";
    WriteKittiPoses(r.trajectory_path, r.run.trajectory.poses);
    r.paired = PairRunWithGroundTruth(gt, r.run.trajectory);
    r.evaluation = EvaluateTrajectory(r.paired.gt, r.paired.est, eval_options);
    PrintRow(table, r);
    runs.push_back(std::move(r));
  }
  return runs;
}

nlohmann::ordered_json ComparedRunJson(const ComparedRun& run, const char* name_key) {
  nlohmann::ordered_json entry = EvaluationToJson(run.evaluation);
  entry[name_key] = run.name;
  entry["trajectory"] = run.trajectory_path;
  entry["fps"] = run.run.fps();
  return entry;
}

void WriteComparisonPlot(const std::string& path, const std::string& title,
                         const std::vector<ComparedRun>& runs) {
  std::vector<PlotSeries> series;
  for (const ComparedRun& r : runs) {
    series.push_back({r.name, r.paired.est, r.evaluation.kitti.per_length});
    // The loops, by frame: marked when every frame was paired (pose k of the plot is frame k).
    if (r.paired.est.size() != r.run.trajectory.poses.size()) continue;
    for (const LoopClosure& l : r.run.loops) series.back().loops.emplace_back(l.frame_a, l.frame_b);
  }
  TrajectoryPlotOptions plot;
  plot.title = title;
  const std::vector<Pose> gt = runs.empty() ? std::vector<Pose>() : runs.front().paired.gt;
  WritePlotImage(path, RenderTrajectoryPlot(gt, series, plot));
}

}  // namespace stereovo
