#include <sys/resource.h>

#include <cstdio>
#include <optional>
#include <string>

#include "apps/commands.h"
#include "apps/ground_truth_argument.h"
#include "apps/mode_argument.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/atomic_file.h"
#include "core/io/loop_file.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

// Peak resident set size of this process so far (Linux reports ru_maxrss in KiB).
double PeakRssMegabytes() {
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) != 0) return 0.0;
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// The configuration with the command line's --mode, --refine and --seed over it.
OdometryOptions RunOptions(const RunArgs& args) {
  OdometryOptions options = LoadOdometryOptions(args.config_path);
  std::optional<OdometryMode> mode;
  if (args.mode) {
    mode.emplace();
    if (!FromName(*args.mode, &*mode)) {
      throw InputError("--mode must be pnp or ba, got '" + *args.mode + "'");
    }
  }
  SelectOdometryMode(mode, args.refine, args.config_path, args.quiet, &options);
  if (args.loops) {
    if (!options.refine) throw InputError("--loops needs --refine (the loops are closed there)");
    options.loops.enable = true;
  }
  if (args.loops_path && !options.loops.enable) {
    throw InputError("--loops-file needs --loops (or loops.enable: true)");
  }
  if (args.seed) {
    if (*args.seed < 0) throw InputError("--seed must be >= 0");
    options.seed = static_cast<uint64_t>(*args.seed);
  }
  return options;
}

// Where --loops writes the accepted loops: --loops-file, or the output with .loops.txt for .txt.
std::string LoopsPath(const RunArgs& args) {
  if (args.loops_path) return *args.loops_path;
  const std::string& out = args.output;
  const std::string stem = out.size() > 4 && out.compare(out.size() - 4, 4, ".txt") == 0
                               ? out.substr(0, out.size() - 4)
                               : out;
  return stem + ".loops.txt";
}

// The report of --report without the evaluation: what ran, on what, and how fast.
nlohmann::ordered_json RunReport(const RunArgs& args, const StereoSequence& seq,
                                 const OdometryOptions& options, const RunSettings& settings,
                                 const RunResult& run) {
  nlohmann::ordered_json report;
  report["sequence"] = args.sequence_dir;
  report["layout"] = seq.layout();
  report["frame"] = settings.body_frame ? "body" : "camera";
  report["rectification"] = RectificationToJson(seq, run);
  report["stereo"] = StereoToJson(run.stereo);
  report["output"] = args.output;
  report["mode"] = ToName(options.mode);
  report["refine"] = options.refine;
  report["config"] = args.config_path.empty() ? nlohmann::ordered_json()
                                              : nlohmann::ordered_json(args.config_path);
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
  return report;
}

// The run's trajectory evaluated against --gt.
TrajectoryEvaluation EvaluateRun(const RunGroundTruth& gt, const RunResult& run,
                                 const EvaluationOptions& options, bool quiet) {
  const PairedRun paired = PairRunWithGroundTruth(gt, run.trajectory);
  if (gt.by_time() && !quiet) {
    std::fprintf(stderr, "--gt %s: %zu of %d frames paired by time\n", gt.path.c_str(),
                 paired.gt.size(), run.frames);
  }
  return EvaluateTrajectory(paired.gt, paired.est, options);
}

// The summary on stderr: frames, speed, stage times, the refinement and the evaluation.
void PrintRunSummary(const RunResult& run, const OdometryOptions& options,
                     const std::string& output, const std::optional<TrajectoryEvaluation>& e) {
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
    const BlockRefinementStats& r = run.backend.refine;
    std::fprintf(stderr,
                 "refinement: %d keyframes in %d blocks (%d failed), %lld landmarks, cost %.6g "
                 "-> %.6g in %.2f s\n",
                 r.keyframes, r.blocks, r.failed_blocks, r.landmarks, r.initial_cost, r.final_cost,
                 r.seconds);
  }
  if (run.backend.loops.ran) {
    const LoopClosureStats& l = run.backend.loops;
    std::fprintf(stderr,
                 "loops: %d accepted of %d candidates (%d verified without agreement), search "
                 "%.2f s, verification %.2f s, pose graph %.2f s\n",
                 l.accepted(), l.candidates,
                 l.outcomes[static_cast<size_t>(LoopRejection::kNoAgreement)], l.search_s,
                 l.verification_s, l.graph.seconds);
    const BlockRefinementStats& r = run.backend.loops_refine;
    if (r.blocks > 0) {
      std::fprintf(stderr,
                   "loops: refined again from the pose graph: %d blocks, %lld loop landmarks, "
                   "cost %.6g -> %.6g in %.2f s\n",
                   r.blocks, r.shared_landmarks, r.initial_cost, r.final_cost, r.seconds);
    }
  }
  if (e) {
    std::fprintf(stderr,
                 "evaluation: t_err %.3f %%  r_err %.4f deg/100m (%d segments)  ATE %.4f m  "
                 "drift %.3f %%\n",
                 e->kitti.t_err_pct(), e->kitti.r_err_deg_per_100m(), e->kitti.segment_count(),
                 e->ate.rmse_m, e->drift_pct);
  }
}

}  // namespace

int RunCommand(const RunArgs& args) {
  const TrajectoryFormat format = ParseTrajectoryFormat(args.format);
  const OdometryOptions options = RunOptions(args);
  EvaluationOptions eval_options;
  if (!args.lengths_m.empty()) eval_options.kitti.lengths_m = args.lengths_m;
  eval_options.Validate();

  const StereoSequence seq =
      OpenSequenceArgument(args.sequence_dir, args.layout, args.rig_path, args.quiet);
  RunSettings settings;
  settings.body_frame = BodyFrameArgument(args.frame, seq, args.sequence_dir);
  SetFrameRange(seq, args.first, args.last, &settings);
  settings.progress = !args.quiet;
  std::optional<RunGroundTruth> gt;
  if (args.gt_path) gt = ReadRunGroundTruth(*args.gt_path, settings.first, settings.last);
  CheckWritable(args.output);
  if (args.report_path) CheckWritable(*args.report_path);
  const std::string loops_path = options.loops.enable ? LoopsPath(args) : "";
  if (!loops_path.empty()) CheckWritable(loops_path);

  InstallStopSignals();
  const RunResult run = RunOdometry(seq, options, settings);
  WriteTrajectory(args.output, run.trajectory, format);
  if (!run.failure.empty()) {
    throw InputError(run.failure + " (the " + std::to_string(run.frames) +
                     " poses before it are in " + args.output + ")");
  }
  const bool complete = run.interrupted_by == 0;
  if (!loops_path.empty() && complete) WriteLoopFile(loops_path, LoopFileEntries(run.loops));
  nlohmann::ordered_json report = RunReport(args, seq, options, settings, run);
  if (!loops_path.empty()) report["loops_file"] = loops_path;
  std::optional<TrajectoryEvaluation> evaluation;
  if (gt && complete) {
    evaluation = EvaluateRun(*gt, run, eval_options, args.quiet);
    report["evaluation"] = EvaluationToJson(*evaluation);
  }
  if (args.report_path) WriteFileAtomically(*args.report_path, JsonReportText(report));

  if (!complete) {
    std::fprintf(stderr, "interrupted by signal %d after %d frames: %s holds their poses\n",
                 run.interrupted_by, run.frames, args.output.c_str());
    return 128 + run.interrupted_by;
  }
  if (!args.quiet) PrintRunSummary(run, options, args.output, evaluation);
  return kExitOk;
}

}  // namespace stereovo
