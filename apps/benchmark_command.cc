#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "apps/benchmark_results.h"
#include "apps/commands.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/atomic_file.h"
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
  return names;
}

std::string SelfPath() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? std::string("stereovo") : p.string();
}

// Runs `args` as a child process; returns its pid.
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

}  // namespace

int BenchmarkCommand(const BenchmarkArgs& args) {
  const std::string& root = args.dataset_root;
  const std::vector<std::string> names = ParseSequences(args.sequences);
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
    if (!fs::is_directory(dir, ec))
      ThrowInputError(dir.string(), 0, "sequence folder does not exist");
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create output folder: " + ec.message());
  // A folder reused from an earlier run must not show that run's manifest or table if this one
  // stops early.
  fs::remove(ManifestFile(out_dir), ec);
  fs::remove(BenchmarkReportFile(out_dir), ec);

  // Run the sequences, `jobs` processes at a time.
  const std::string self = SelfPath();
  std::map<pid_t, size_t> running;
  std::vector<int> status(names.size(), -1);
  size_t next = 0;
  while (next < names.size() || !running.empty()) {
    while (next < names.size() && static_cast<int>(running.size()) < jobs) {
      const std::string& n = names[next];
      const std::string sequence_dir = (fs::path(root) / "sequences" / n).string();
      const std::string output = TrajectoryFile(out_dir, n);
      const std::string report = RunReportFile(out_dir, n);
      std::vector<std::string> cmd = {self,   "run",        "--quiet",    "--mode",
                                      mode,   "--sequence", sequence_dir, "--output",
                                      output, "--report",   report};
      if (args.config_path) {
        cmd.push_back("--config");
        cmd.push_back(*args.config_path);
      }
      std::fprintf(stderr, "benchmark: sequence %s started\n", n.c_str());
      running[Spawn(cmd)] = next++;
    }
    int wstatus = 0;
    const pid_t done = ::wait(&wstatus);
    if (done < 0) break;
    const size_t idx = running[done];
    running.erase(done);
    status[idx] = WIFEXITED(wstatus) ? WEXITSTATUS(wstatus) : 128 + WTERMSIG(wstatus);
    std::fprintf(stderr, "benchmark: sequence %s finished (status %d)\n", names[idx].c_str(),
                 status[idx]);
  }

  // The table and benchmark.json are built from the result files as written, the same way a
  // merge of shards builds them.
  WriteSequenceResults(root, names, status, eval_options, out_dir);
  ShardManifest manifest;
  manifest.mode = mode;
  manifest.sequences = names;
  manifest.lengths_m = eval_options.kitti.lengths_m;
  manifest.ran = names;
  WriteFileAtomically(ManifestFile(out_dir), JsonReportText(ShardManifestToJson(manifest)));
  const BenchmarkSummary summary = SummarizeBenchmark(ReadSequenceResults(out_dir, names), mode,
                                                      eval_options.kitti, out_dir, "all");
  std::fputs(summary.table.c_str(), stdout);
  WriteFileAtomically(BenchmarkReportFile(out_dir), JsonReportText(summary.report));
  return summary.all_ok ? kExitOk : kExitFailure;
}

}  // namespace stereovo
