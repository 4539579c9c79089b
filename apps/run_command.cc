#include <sys/resource.h>

#include <cstdio>
#include <string>

#include "apps/commands.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_association.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/atomic_file.h"
#include "core/io/euroc_ground_truth.h"
#include "core/io/kitti_oxts.h"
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

// --gt with times of its own (a KITTI raw drive's oxts/, TUM, EuRoC): read whole, to be paired
// with the run's frames by time. Empty for a KITTI pose file, which is paired by index.
Trajectory ReadTimedGroundTruth(const std::string& path) {
  if (IsKittiOxtsFolder(path)) return ReadKittiOxtsGroundTruth(path);
  Trajectory gt = ReadTrajectory(ResolveGroundTruthPath(path));
  return gt.has_timestamps() ? gt : Trajectory{};
}

// The run's poses and the ground truth's paired by time (eval's default association), both
// taken relative to the first pair; throws InputError with fewer than 2 pairs.
void PairWithTimedGroundTruth(const std::string& gt_path, const Trajectory& gt,
                              const Trajectory& run, std::vector<Pose>* gt_poses,
                              std::vector<Pose>* est_poses) {
  const std::vector<AssociatedPair> pairs =
      AssociateByTime(TimestampsInNs(gt), TimestampsInNs(run), TimeAssociationOptions{});
  if (pairs.size() < 2) {
    throw InputError("--gt " + gt_path + ": " + std::to_string(pairs.size()) + " of " +
                     std::to_string(run.size()) +
                     " frames are within 0.01 s of a ground-truth time; at least 2 are needed");
  }
  const Pose gt0 = gt.poses[static_cast<size_t>(pairs.front().gt)].inverse();
  const Pose est0 = run.poses[static_cast<size_t>(pairs.front().est)].inverse();
  for (const AssociatedPair& p : pairs) {
    gt_poses->push_back(gt0 * gt.poses[static_cast<size_t>(p.gt)]);
    est_poses->push_back(est0 * run.poses[static_cast<size_t>(p.est)]);
  }
}

}  // namespace

int RunCommand(const RunArgs& args) {
  const std::string& sequence_dir = args.sequence_dir;
  const std::string& output = args.output;
  const TrajectoryFormat format = ParseTrajectoryFormat(args.format);
  const std::string& config_path = args.config_path;
  OdometryOptions options = LoadOdometryOptions(config_path);
  if (args.mode && !FromName(*args.mode, &options.mode)) {
    throw InputError("--mode must be pnp or ba, got '" + *args.mode + "'");
  }
  if (args.refine) options.refine = true;
  if (options.refine && options.mode != OdometryMode::kBa) {
    throw InputError("--refine needs --mode ba");
  }
  if (args.seed) {
    if (*args.seed < 0) throw InputError("--seed must be >= 0");
    options.seed = static_cast<uint64_t>(*args.seed);
  }
  const bool quiet = args.quiet;
  EvaluationOptions eval_options;
  if (!args.lengths_m.empty()) eval_options.kitti.lengths_m = args.lengths_m;
  eval_options.Validate();

  const StereoSequence seq = OpenSequenceArgument(sequence_dir, args.layout, args.rig_path, quiet);
  const bool body_frame = args.frame == "body";
  if (body_frame && !seq.T_body_cam0()) {
    throw InputError("--frame body: " + sequence_dir +
                     " has no body frame (EuRoC's T_BS, or a camchain's T_cam_imu)");
  }
  RunSettings settings;
  SetFrameRange(seq, args.first, args.last, &settings);
  settings.progress = !quiet;
  settings.body_frame = body_frame;
  std::vector<Pose> gt;
  Trajectory gt_timed;
  if (args.gt_path) {
    gt_timed = ReadTimedGroundTruth(*args.gt_path);
    if (gt_timed.size() == 0)
      gt = ReadGroundTruthRange(*args.gt_path, settings.first, settings.last);
  }
  CheckWritable(output);
  if (args.report_path) CheckWritable(*args.report_path);

  InstallStopSignals();
  const RunResult run = RunOdometry(seq, options, settings);
  WriteTrajectory(output, run.trajectory, format);
  if (!run.failure.empty()) {
    throw InputError(run.failure + " (the " + std::to_string(run.frames) +
                     " poses before it are in " + output + ")");
  }

  nlohmann::ordered_json report;
  report["sequence"] = sequence_dir;
  report["layout"] = seq.layout();
  report["frame"] = body_frame ? "body" : "camera";
  report["rectification"] = RectificationToJson(seq, run);
  report["stereo"] = StereoToJson(run.stereo);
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
  std::vector<Pose> est = run.trajectory.poses;
  if (gt_timed.size() > 0 && complete) {
    est.clear();
    PairWithTimedGroundTruth(*args.gt_path, gt_timed, run.trajectory, &gt, &est);
    if (!quiet) {
      std::fprintf(stderr, "--gt %s: %zu of %d frames paired by time\n", args.gt_path->c_str(),
                   gt.size(), run.frames);
    }
  }
  if (!gt.empty() && complete) {
    evaluation = EvaluateTrajectory(gt, est, eval_options);
    report["evaluation"] = EvaluationToJson(evaluation);
  }
  if (args.report_path) WriteFileAtomically(*args.report_path, JsonReportText(report));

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
      const BlockRefinementStats& r = run.backend.refine;
      std::fprintf(stderr,
                   "refinement: %d keyframes in %d blocks (%d failed), %lld landmarks, cost %.6g "
                   "-> %.6g in %.2f s\n",
                   r.keyframes, r.blocks, r.failed_blocks, r.landmarks, r.initial_cost,
                   r.final_cost, r.seconds);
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
