#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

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
    if (!fs::is_directory(dir, ec)) ThrowInputError(dir.string(), 0, "sequence folder does not exist");
  }
  std::error_code ec;
  fs::create_directories(out_dir, ec);
  if (ec) throw InputError(out_dir + ": cannot create output folder: " + ec.message());

  // Run the sequences, `jobs` processes at a time.
  const std::string self = SelfPath();
  std::map<pid_t, size_t> running;
  std::vector<int> status(names.size(), -1);
  size_t next = 0;
  while (next < names.size() || !running.empty()) {
    while (next < names.size() && static_cast<int>(running.size()) < jobs) {
      std::vector<std::string> cmd = {self, "run", "--quiet", "--mode", mode, "--sequence",
                                      (fs::path(root) / "sequences" / names[next]).string(),
                                      "--output", out_dir + "/" + names[next] + ".txt",
                                      "--report", out_dir + "/" + names[next] + ".json"};
      if (args.config_path) {
        cmd.push_back("--config");
        cmd.push_back(*args.config_path);
      }
      std::fprintf(stderr, "benchmark: sequence %s started\n", names[next].c_str());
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

  std::printf("%-6s %7s %10s %9s %12s %9s %9s\n", "seq", "frames", "length m", "t_err %",
              "r_err", "ATE m", "drift %");
  std::vector<TrajectoryEvaluation> evaluations;
  nlohmann::ordered_json per_sequence = nlohmann::ordered_json::array();
  bool all_ok = true;
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string est_path = out_dir + "/" + names[i] + ".txt";
    const std::string gt_path = (fs::path(root) / "poses" / (names[i] + ".txt")).string();
    if (status[i] != 0) {
      std::printf("%-6s failed (exit status %d)\n", names[i].c_str(), status[i]);
      all_ok = false;
      continue;
    }
    if (!fs::is_regular_file(gt_path, ec)) {
      std::printf("%-6s %s written (no ground truth)\n", names[i].c_str(), est_path.c_str());
      continue;
    }
    const std::vector<Pose> gt = ReadKittiPoses(gt_path);
    WarnAboutGroundTruth(gt_path, gt, 0);
    const std::vector<Pose> est = ReadKittiPoses(est_path);
    if (gt.size() != est.size()) {
      throw InputError(gt_path + ": has " + std::to_string(gt.size()) + " poses, " + est_path +
                       " has " + std::to_string(est.size()));
    }
    const TrajectoryEvaluation e = EvaluateTrajectory(gt, est, eval_options);
    std::printf("%-6s %7d %10.1f %9.3f %12.4f %9.3f %9.3f\n", names[i].c_str(), e.frames,
                e.path_length_m, e.kitti.t_err_pct(), e.kitti.r_err_deg_per_100m(), e.ate.rmse_m,
                e.drift_pct);
    nlohmann::ordered_json entry = EvaluationToJson(e);
    entry["sequence"] = names[i];
    per_sequence.push_back(std::move(entry));
    evaluations.push_back(e);
  }
  nlohmann::ordered_json report = {{"mode", mode}, {"sequences", std::move(per_sequence)}};
  if (!evaluations.empty()) {
    const KittiMetricResult pooled = PoolKittiMetric(evaluations, eval_options);
    std::printf("%-6s %7s %10s %9.3f %12.4f   (%d segments pooled)\n", "all", "", "",
                pooled.t_err_pct(), pooled.r_err_deg_per_100m(), pooled.segment_count());
    report["t_err_pct"] = pooled.t_err_pct();
    report["r_err_deg_per_100m"] = pooled.r_err_deg_per_100m();
    report["segments"] = pooled.segment_count();
  }
  std::printf("(r_err in deg/100 m)\n");
  WriteFileAtomically(out_dir + "/benchmark.json", JsonReportText(report));
  return all_ok ? kExitOk : kExitFailure;
}

}  // namespace stereovo
