#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "apps/benchmark_results.h"
#include "apps/child_processes.h"
#include "apps/commands.h"
#include "apps/ground_truth_argument.h"
#include "apps/shard_plan.h"
#include "backend/odometry_config.h"
#include "core/config/text_parsing.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/atomic_file.h"
#include "core/io/kitti_layout.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

namespace fs = std::filesystem;

// "00-10", "00,03,07" or a mix: names keep the width of the input ("00").
std::vector<std::string> ParseSequences(const std::string& spec) {
  std::vector<std::string> names;
  size_t start = 0;
  while (start <= spec.size()) {
    const size_t comma = std::min(spec.find(',', start), spec.size());
    const std::string item = spec.substr(start, comma - start);
    const size_t dash = item.find('-');
    auto number = [&](const std::string& s) {
      if (s.empty() || s.size() > 6 || s.find_first_not_of("0123456789") != std::string::npos) {
        throw InputError("--sequences: '" + spec + "' is not a list like 00-10 or 00,03,07");
      }
      return std::stoi(s);
    };
    if (dash == std::string::npos) {
      number(item);
      names.push_back(item);
    } else {
      const std::string a = item.substr(0, dash);
      const int lo = number(a);
      const int hi = number(item.substr(dash + 1));
      if (hi < lo) throw InputError("--sequences: empty range '" + item + "'");
      for (int i = lo; i <= hi; ++i) {
        std::string n = std::to_string(i);
        if (n.size() < a.size()) n = std::string(a.size() - n.size(), '0') + n;
        names.push_back(n);
      }
    }
    start = comma + 1;
  }
  for (size_t i = 0; i < names.size(); ++i) {
    if (std::find(names.begin(), names.begin() + i, names[i]) != names.begin() + i) {
      throw InputError("--sequences: '" + spec + "' lists sequence " + names[i] + " twice");
    }
  }
  return names;
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("stereovo") : p.string();
}

// Runs `args` as a child process; returns its pid (-1 when fork fails).
pid_t Spawn(const std::vector<std::string>& args) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(argv[0], argv.data());
    std::_Exit(127);
  }
  return pid;
}

// Evaluates each run of `names` against its ground truth (when there is one) and writes
// DIR/NN.result.json.
void WriteSequenceResults(const std::string& root, const std::vector<std::string>& names,
                          const std::vector<int>& status, const EvaluationOptions& eval_options,
                          const std::string& out_dir) {
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string est_path = TrajectoryFile(out_dir, names[i]);
    const std::string gt_path = (fs::path(root) / "poses" / (names[i] + ".txt")).string();
    std::error_code ec;
    const bool has_gt = fs::is_regular_file(gt_path, ec);
    std::optional<TrajectoryEvaluation> evaluation;
    if (status[i] == 0 && has_gt) {
      const std::vector<Pose> gt = ReadKittiPoses(gt_path);
      WarnAboutGroundTruth(gt_path, gt, 0);
      const std::vector<Pose> est = ReadKittiPoses(est_path);
      if (gt.size() != est.size()) {
        throw InputError(gt_path + ": has " + std::to_string(gt.size()) + " poses, " + est_path +
                         " has " + std::to_string(est.size()));
      }
      evaluation = EvaluateTrajectory(gt, est, eval_options);
    }
    WriteFileAtomically(ResultFile(out_dir, names[i]),
                        JsonReportText(SequenceResultToJson(names[i], status[i], has_gt,
                                                            evaluation ? &*evaluation : nullptr)));
  }
}

// The result files of `names` in `dir`, in that order.
std::vector<SequenceResult> ReadSequenceResults(const std::string& dir,
                                                const std::vector<std::string>& names) {
  std::vector<SequenceResult> results;
  for (const std::string& n : names) results.push_back(ReadSequenceResult(ResultFile(dir, n), n));
  return results;
}

// The end of a run, of a shard and of a merge: writes DIR/shard.json, prints the table of
// `results` (in the order of the manifest's `ran`) and, when they are the whole benchmark (shard
// 1/1), writes DIR/benchmark.json.
int FinishBenchmark(const ShardManifest& manifest, const std::vector<SequenceResult>& results,
                    const KittiMetricOptions& kitti, const std::string& out_dir) {
  WriteFileAtomically(ManifestFile(out_dir), JsonReportText(ShardManifestToJson(manifest)));
  const bool whole = manifest.shard.count == 1;
  const BenchmarkSummary summary =
      SummarizeBenchmark(results, manifest.mode, kitti, out_dir, whole ? "all" : "shard");
  std::fputs(summary.table.c_str(), stdout);
  if (whole) {
    WriteFileAtomically(BenchmarkReportFile(out_dir), JsonReportText(summary.report));
  } else {
    std::printf(
        "shard %d/%d: %zu of %zu sequences; the table of all: stereovo benchmark --merge "
        "DIR1,DIR2,.. --out DIR\n",
        manifest.shard.index, manifest.shard.count, manifest.ran.size(), manifest.sequences.size());
  }
  return summary.all_ok ? kExitOk : kExitFailure;
}

// The manifests of the --merge folders, checked to be shards of one benchmark (same shard
// count, mode, sequences and segment lengths).
std::vector<ShardManifest> ReadShardManifests(const std::vector<std::string>& dirs) {
  std::vector<ShardManifest> manifests;
  for (const std::string& d : dirs) manifests.push_back(ReadShardManifest(d));
  const ShardManifest& first = manifests[0];
  for (size_t i = 1; i < manifests.size(); ++i) {
    const ShardManifest& m = manifests[i];
    auto differs = [&](const std::string& what) {
      throw InputError("--merge: " + ManifestFile(dirs[0]) + " and " + ManifestFile(dirs[i]) +
                       " differ in " + what + ": not shards of one benchmark");
    };
    if (m.shard.count != first.shard.count) differs("the number of shards");
    if (m.mode != first.mode) differs("the mode");
    if (m.sequences != first.sequences) differs("the sequences requested");
    if (m.lengths_m != first.lengths_m) differs("the segment lengths");
  }
  return manifests;
}

// Which folder (index into `dirs`) holds each requested sequence; throws InputError when one is
// in two folders, in none, or a folder ran a sequence not requested.
std::map<std::string, size_t> LocateSequences(const std::vector<std::string>& dirs,
                                              const std::vector<ShardManifest>& manifests) {
  const ShardManifest& first = manifests[0];
  auto describe = [&](size_t i) {
    return dirs[i] + " (shard " + std::to_string(manifests[i].shard.index) + "/" +
           std::to_string(manifests[i].shard.count) + ")";
  };
  std::map<std::string, size_t> holder;
  for (size_t i = 0; i < manifests.size(); ++i) {
    for (const std::string& n : manifests[i].ran) {
      if (std::find(first.sequences.begin(), first.sequences.end(), n) == first.sequences.end()) {
        ThrowInputError(ManifestFile(dirs[i]), 0, "ran sequence " + n + ", which is not requested");
      }
      const auto [it, inserted] = holder.emplace(n, i);
      if (!inserted) {
        throw InputError("--merge: sequence " + n + " is in " + describe(it->second) + " and in " +
                         describe(i));
      }
    }
  }
  std::string missing;
  for (const std::string& n : first.sequences) {
    if (holder.count(n) == 0) missing += (missing.empty() ? "" : ", ") + n;
  }
  if (!missing.empty()) {
    throw InputError("--merge: sequence" +
                     std::string(missing.find(',') == std::string::npos ? "" : "s") + " " +
                     missing + " missing: in none of the shard folders given (of " +
                     std::to_string(first.shard.count) + " shards)");
  }
  return holder;
}

// The result of each requested sequence from the folder holding it; a run that succeeded must
// have left its trajectory.
std::vector<SequenceResult> ReadMergedResults(const std::vector<std::string>& dirs,
                                              const std::vector<std::string>& sequences,
                                              const std::map<std::string, size_t>& holder) {
  std::vector<SequenceResult> results;
  for (const std::string& n : sequences) {
    const std::string& dir = dirs[holder.at(n)];
    results.push_back(ReadSequenceResult(ResultFile(dir, n), n));
    if (results.back().exit_status == 0 && !fs::is_regular_file(TrajectoryFile(dir, n))) {
      ThrowInputError(TrajectoryFile(dir, n), 0, "missing (its result says the run succeeded)");
    }
  }
  return results;
}

// Copies each sequence's trajectory, run report and result file into `out_dir`.
void CopyShardFiles(const std::vector<std::string>& dirs, const std::vector<std::string>& sequences,
                    const std::map<std::string, size_t>& holder, const std::string& out_dir) {
  std::error_code ec;
  CreateFolders(out_dir);
  for (const std::string& n : sequences) {
    const std::string& dir = dirs[holder.at(n)];
    for (const std::string& from :
         {TrajectoryFile(dir, n), RunReportFile(dir, n), ResultFile(dir, n)}) {
      if (!fs::is_regular_file(from, ec)) continue;  // a failed run may have left no file
      WriteFileAtomically((fs::path(out_dir) / fs::path(from).filename()).string(),
                          ReadFileText(from));
    }
  }
}

// `--merge D1,D2,..`: checks that the shard folders are the parts of one benchmark, each sequence
// in exactly one, copies their files into `out_dir` and builds the table and benchmark.json from
// their result files, as the whole run does from its own.
int MergeShards(const BenchmarkArgs& args) {
  const std::vector<std::string>& dirs = args.merge_dirs;
  const std::string& out_dir = args.out_dir;
  for (const std::string& d : dirs) {
    std::error_code ec;
    if (fs::equivalent(d, out_dir, ec)) {
      throw InputError("--out " + out_dir + " is one of the --merge folders; give a new folder");
    }
  }
  const std::vector<ShardManifest> manifests = ReadShardManifests(dirs);
  const ShardManifest& first = manifests[0];
  const std::map<std::string, size_t> holder = LocateSequences(dirs, manifests);
  KittiMetricOptions kitti;
  kitti.lengths_m = first.lengths_m;
  try {
    kitti.Validate();
  } catch (const InputError& e) {
    ThrowInputError(ManifestFile(dirs[0]), 0, std::string("lengths_m: ") + e.what());
  }
  // Everything is read and checked before anything is written.
  const std::vector<SequenceResult> results = ReadMergedResults(dirs, first.sequences, holder);
  CopyShardFiles(dirs, first.sequences, holder, out_dir);
  // The merged folder is the whole benchmark, as a run without --shard writes it.
  ShardManifest merged = first;
  merged.shard = ShardSpec{};
  merged.ran = first.sequences;
  return FinishBenchmark(merged, results, kitti, out_dir);
}

}  // namespace

int BenchmarkCommand(const BenchmarkArgs& args) {
  if (!args.merge_dirs.empty()) return MergeShards(args);
  const std::string& root = args.dataset_root;
  if (root.empty()) throw InputError("--dataset is required (unless --merge DIR1,DIR2,..)");
  const std::vector<std::string> names = ParseSequences(args.sequences);
  const ShardSpec shard = args.shard ? ParseShardSpec(*args.shard) : ShardSpec{};
  const std::string& mode = args.mode;
  const int jobs = args.jobs;
  if (jobs < 1 || jobs > 64) throw InputError("--jobs must be in [1, 64]");
  const std::string& out_dir = args.out_dir;
  EvaluationOptions eval_options;
  if (!args.lengths_m.empty()) eval_options.kitti.lengths_m = args.lengths_m;
  eval_options.Validate();
  if (args.config_path) LoadOdometryOptions(*args.config_path);  // fail early on a bad file
  for (const std::string& n : names) {
    const fs::path dir = fs::path(root) / "sequences" / n;
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) {
      ThrowInputError(dir.string(), 0, "sequence folder does not exist");
    }
  }
  // This shard's sequences, from the frame counts of all requested ones (opening a sequence
  // checks its layout and reads only its first image pair).
  std::vector<std::string> ran = names;
  if (shard.count > 1) {
    std::vector<size_t> frames;
    for (const std::string& n : names) {
      frames.push_back(OpenKittiSequence((fs::path(root) / "sequences" / n).string()).size());
    }
    ran = PlanShards(names, frames, shard.count)[shard.index - 1];
  }
  std::error_code ec;
  CreateFolders(out_dir);
  // A folder reused from an earlier run must not show that run's manifest or table if this one
  // stops early.
  fs::remove(ManifestFile(out_dir), ec);
  fs::remove(BenchmarkReportFile(out_dir), ec);

  // Run the sequences, `jobs` processes at a time.
  const std::string self = SelfPath();
  auto start = [&](size_t index) {
    const std::string& n = ran[index];
    std::vector<std::string> cmd = {self,
                                    "run",
                                    "--quiet",
                                    "--mode",
                                    mode,
                                    "--sequence",
                                    (fs::path(root) / "sequences" / n).string(),
                                    "--output",
                                    TrajectoryFile(out_dir, n),
                                    "--report",
                                    RunReportFile(out_dir, n)};
    if (args.config_path) {
      cmd.push_back("--config");
      cmd.push_back(*args.config_path);
    }
    std::fprintf(stderr, "benchmark: sequence %s started\n", n.c_str());
    return Spawn(cmd);
  };
  auto ended = [&](size_t index, int status) {
    std::fprintf(stderr, "benchmark: sequence %s finished (status %d)\n", ran[index].c_str(),
                 status);
  };
  const std::vector<int> status = RunChildProcesses(
      ran.size(), jobs, start, [](int* wstatus) { return ::wait(wstatus); }, ended);

  // The table and benchmark.json are built from the result files as written, as a merge of
  // shards builds them.
  WriteSequenceResults(root, ran, status, eval_options, out_dir);
  ShardManifest manifest;
  manifest.shard = shard;
  manifest.mode = mode;
  manifest.sequences = names;
  manifest.lengths_m = eval_options.kitti.lengths_m;
  manifest.ran = ran;
  return FinishBenchmark(manifest, ReadSequenceResults(out_dir, ran), eval_options.kitti, out_dir);
}

}  // namespace stereovo
