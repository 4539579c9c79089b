#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "apps/shard_plan.h"
#include "core/eval/kitti_metric.h"
#include "core/eval/trajectory_metrics.h"

namespace stereovo {

// The files of `stereovo benchmark` in its output folder, and the one function that turns the
// per-sequence results into the table and benchmark.json. A plain run, a shard and a merge of
// shards all write the per-sequence results first and build the table from the files, so the
// merged table and report are those of the plain run by construction.

std::string TrajectoryFile(const std::string& dir, const std::string& sequence);  // DIR/NN.txt
std::string RunReportFile(const std::string& dir, const std::string& sequence);   // DIR/NN.json
std::string ResultFile(const std::string& dir, const std::string& sequence);      // NN.result.json
std::string ManifestFile(const std::string& dir);                                 // DIR/shard.json
std::string BenchmarkReportFile(const std::string& dir);                          // benchmark.json

// DIR/NN.result.json: what the table needs of one sequence.
struct SequenceResult {
  std::string sequence;
  int exit_status = 0;  // of its `stereovo run`
  bool has_ground_truth = false;
  // EvaluationToJson of the run against the ground truth; null when the run failed or there is
  // no ground truth.
  nlohmann::ordered_json evaluation;
  std::vector<KittiSegmentError> segments;  // the devkit segments, pooled over sequences
};

// {"sequence", "exit_status", "ground_truth", "evaluation", "kitti_segments"}; evaluation and
// segments from `evaluation` (null and [] when it is null).
nlohmann::ordered_json SequenceResultToJson(const std::string& sequence, int exit_status,
                                            bool has_ground_truth,
                                            const TrajectoryEvaluation* evaluation);

// Reads and checks a result file written for `sequence`. Throws InputError naming the file.
SequenceResult ReadSequenceResult(const std::string& path, const std::string& sequence);

// DIR/shard.json: which part of which benchmark a folder holds. A plain run (and a merge) is
// shard 1/1 and holds every sequence.
struct ShardManifest {
  ShardSpec shard;
  std::string mode;
  std::vector<std::string> sequences;  // all requested, in the order given
  std::vector<double> lengths_m;       // the KITTI segment lengths of the evaluation
  std::vector<std::string> ran;        // this shard's, in the order of `sequences`
};

// {"shard": K, "shards": N, "mode", "sequences", "lengths_m", "ran"}.
nlohmann::ordered_json ShardManifestToJson(const ShardManifest& manifest);

// Reads and checks DIR/shard.json. Throws InputError naming the file and the key.
ShardManifest ReadShardManifest(const std::string& dir);

struct BenchmarkSummary {
  std::string table;              // printed on stdout
  nlohmann::ordered_json report;  // benchmark.json
  bool all_ok = true;             // every run exited with status 0
};

// One table row per result in the given order, then the KITTI metric pooled over the segments of
// all of them (row `pooled_label`), as the leaderboard averages. `out_dir` names the trajectory
// of a sequence without ground truth.
BenchmarkSummary SummarizeBenchmark(const std::vector<SequenceResult>& results,
                                    const std::string& mode, const KittiMetricOptions& kitti,
                                    const std::string& out_dir, const std::string& pooled_label);

}  // namespace stereovo
