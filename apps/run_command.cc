#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "apps/args.h"
#include "apps/commands.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

// Peak resident set size of this process so far (Linux reports ru_maxrss in KiB).
double PeakRssMegabytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

const char* kUsage =
    "usage: stereovo run --sequence DIR --output FILE [options]\n"
    "  --sequence DIR       KITTI odometry sequence folder (image_0/, image_1/, calib.txt)\n"
    "  --output FILE        trajectory, one pose per input frame, the first the identity\n"
    "  --config FILE        YAML configuration (configs/kitti.yaml documents every key)\n"
    "  --mode pnp|ba        frontend only, or with the sliding-window bundle adjustment\n"
    "  --refine             after the run, batch bundle adjustment over all keyframes (ba)\n"
    "  --format kitti|tum   output format (default kitti)\n"
    "  --gt FILE            ground truth: the summary includes the evaluation\n"
    "  --lengths L1,L2,..   KITTI segment lengths for --gt (default 100,...,800 m)\n"
    "  --report FILE.json   frames, fps, stage times, keyframes, lost frames, evaluation\n"
    "  --first N --last M   frame range (inclusive)\n"
    "  --seed S             RANSAC seed (default from the config, 1)\n"
    "  --quiet              no progress or summary on stderr\n";

}  // namespace

int RunCommand(int argc, char** argv) {
  if (argc >= 1 && std::string(argv[0]) == "--help") {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  const Args args(argc, argv,
                  {"sequence", "output", "config", "mode", "format", "gt", "report", "first",
                   "last", "seed", "lengths"},
                  {"quiet", "refine"});
  const std::string sequence_dir = args.Require("sequence");
  const std::string output = args.Require("output");
  const TrajectoryFormat format = ParseTrajectoryFormat(args.Get("format", "kitti"));
  const std::string config_path = args.Get("config");
  OdometryOptions options = LoadOdometryOptions(config_path);
  if (args.Has("mode")) {
    const std::string mode = args.Get("mode");
    if (!FromName(mode, &options.mode)) {
      throw InputError("--mode must be 'pnp' or 'ba', got '" + mode + "'");
    }
  }
  if (args.Switch("refine")) options.refine = true;
  if (options.refine && options.mode != OdometryMode::kBa) {
    throw InputError("--refine needs --mode ba");
  }
  if (args.Has("seed")) {
    const int seed = args.GetInt("seed", 1);
    if (seed < 0) throw InputError("--seed must be >= 0");
    options.seed = static_cast<uint64_t>(seed);
  }
  const bool quiet = args.Switch("quiet");
  EvaluationOptions eval_options;
  if (args.Has("lengths")) eval_options.kitti.lengths_m = args.GetDoubleList("lengths");
  eval_options.Validate();

  const KittiSequence seq = KittiSequence::Open(sequence_dir);
  if (!seq.has_times_file() && !quiet) {
    std::fprintf(stderr, "warning: %s/times.txt is missing; assuming 0.1 s between frames\n",
                 sequence_dir.c_str());
  }
  RunSettings settings;
  settings.first = args.GetInt("first", 0);
  settings.last = args.GetInt("last", static_cast<int>(seq.size()) - 1);
  settings.progress = !quiet;
  const int n = static_cast<int>(seq.size());
  if (settings.first < 0 || settings.first >= n) {
    throw InputError("--first must be in [0, " + std::to_string(n - 1) + "]");
  }
  if (settings.last < settings.first || settings.last >= n) {
    throw InputError("--last must be in [" + std::to_string(settings.first) + ", " +
                     std::to_string(n - 1) + "]");
  }
  std::vector<Pose> gt;
  if (args.Has("gt")) gt = ReadGroundTruthRange(args.Get("gt"), settings.first, settings.last);
  CheckWritable(output);
  if (args.Has("report")) CheckWritable(args.Get("report"));

  InstallStopSignals();
  const RunResult run = RunOdometry(seq, options, settings);
  WriteTrajectory(output, run.trajectory, format);
  if (!run.failure.empty()) {
    throw InputError(run.failure + " (the " + std::to_string(run.frames) +
                     " poses before it are in " + output + ")");
  }

  nlohmann::ordered_json report;
  report["sequence"] = sequence_dir;
  report["output"] = output;
  report["mode"] = ToName(options.mode);
  report["refine"] = options.refine;
  report["config"] =
      config_path.empty() ? nlohmann::ordered_json() : nlohmann::ordered_json(config_path);
  report["seed"] = options.seed;
  report["frames"] = run.frames;
  report["seconds"] = run.seconds;
  report["fps"] = run.fps();
  report["keyframes"] = run.keyframes;
  report["lost_frames"] = run.lost_frames;
  report["interrupted"] = run.interrupted_by != 0;
  report["stages"] = StageTimesToJson(run.times);
  // Per-frame wall time (ms, decode wait included), to check that it stays flat over a sequence.
  if (run.times.samples().count("frame")) report["frame_ms"] = run.times.samples().at("frame");
  report["peak_rss_mb"] = PeakRssMegabytes();
  report["backend"] = BackendStatsToJson(run.backend);
  const bool complete = run.interrupted_by == 0;
  TrajectoryEvaluation evaluation;
  if (!gt.empty() && complete) {
    evaluation = EvaluateTrajectory(gt, run.trajectory.poses, eval_options);
    report["evaluation"] = EvaluationToJson(evaluation);
  }
  if (args.Has("report")) WriteFileAtomically(args.Get("report"), JsonReportText(report));

  if (!complete) {
    std::fprintf(stderr, "interrupted by signal %d after %d frames: %s holds their poses\n",
                 run.interrupted_by, run.frames, output.c_str());
    return 128 + run.interrupted_by;
  }
  if (!quiet) {
    std::fprintf(stderr, "%d frames in %.2f s (%.1f fps), mode %s%s, %d keyframes, %d lost -> %s\n",
                 run.frames, run.seconds, run.fps(), ToName(options.mode),
                 options.refine ? "+refine" : "", run.keyframes, run.lost_frames, output.c_str());
    std::string stages;
    for (const char* stage : {"decode", "detect", "stereo", "associate", "pose", "backend"}) {
      if (!run.times.samples().count(stage)) continue;
      char buf[96];
      std::snprintf(buf, sizeof(buf), "  %s %.1f/%.1f", stage, run.times.Percentile(stage, 50),
                    run.times.Percentile(stage, 95));
      stages += buf;
    }
    std::fprintf(stderr, "stage ms (median/p95):%s\n", stages.c_str());
    if (run.backend.refined) {
      std::fprintf(stderr, "refinement: %d keyframes, %d landmarks, cost %.6g -> %.6g in %.2f s\n",
                   run.backend.refine_keyframes, run.backend.refine_landmarks,
                   run.backend.refine_initial_cost, run.backend.refine_final_cost,
                   run.backend.refine_seconds);
    }
    if (!gt.empty()) {
      std::fprintf(stderr,
                   "evaluation: t_err %.3f %%  r_err %.4f deg/100m (%d segments)  ATE %.4f m  "
                   "drift %.3f %%\n",
                   evaluation.kitti.t_err_pct(), evaluation.kitti.r_err_deg_per_100m(),
                   evaluation.kitti.segment_count(), evaluation.ate.rmse_m, evaluation.drift_pct);
    }
  }
  return kExitOk;
}

}  // namespace stereovo
