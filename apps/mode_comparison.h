#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/ground_truth_argument.h"
#include "apps/sequence_runner.h"
#include "core/eval/trajectory_metrics.h"

namespace stereovo {

// What `compare` and `demo` share: the odometry run over one sequence in several modes, each
// trajectory written and evaluated against the ground truth, a row of a table printed as each
// run ends, and a top view of them all.

// One run of a comparison: its name (the trajectory's file stem, the table's row) and options.
struct ComparedMode {
  std::string name;
  OdometryOptions options;
};

struct ComparedRun {
  std::string name;
  std::string trajectory_path;  // DIR/NAME.txt, KITTI format
  RunResult run;
  PairedRun paired;  // the run's poses and the ground truth's, paired
  TrajectoryEvaluation evaluation;
};

// The table printed on stdout: the runs' names left-aligned under `name_title`, then one column
// per number, right-aligned, each after a space.
struct ComparisonTable {
  struct Column {
    const char* title;
    int width;
    int decimals;
    double (*value)(const ComparedRun&);
  };
  const char* name_title;
  int name_width;
  std::vector<Column> columns;
};

// Runs each mode over the frames of `settings` (labelled with the mode's name), writes
// DIR/NAME.txt, evaluates it against `gt` and prints its row of `table` (the header before the
// first run). Stops after a run that a signal interrupted, *interrupted_by getting the signal
// (0 when every run completed); throws InputError when a frame cannot be read.
std::vector<ComparedRun> RunComparison(const StereoSequence& sequence,
                                       const std::vector<ComparedMode>& modes, RunSettings settings,
                                       const RunGroundTruth& gt,
                                       const EvaluationOptions& eval_options,
                                       const ComparisonTable& table, const std::string& out_dir,
                                       int* interrupted_by);

// The evaluation of a run as JSON, then `name_key` (its name), trajectory and fps.
nlohmann::ordered_json ComparedRunJson(const ComparedRun& run, const char* name_key);

// A top view of the runs over the ground truth (as paired with the first run's frames) and
// their errors by segment length, as a PNG file.
void WriteComparisonPlot(const std::string& path, const std::string& title,
                         const std::vector<ComparedRun>& runs);

}  // namespace stereovo
