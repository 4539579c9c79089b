#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/ground_truth_argument.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/eval/trajectory_plot.h"
#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

struct Variant {
  const char* name;
  OdometryMode mode;
  bool refine;
};

}  // namespace

int CompareCommand(const CompareArgs& args) {
  const std::string& out_dir = args.out_dir;
  const OdometryOptions base = LoadOdometryOptions(args.config_path);
  EvaluationOptions eval_options;
  if (!args.lengths_m.empty()) eval_options.kitti.lengths_m = args.lengths_m;
  eval_options.Validate();
  const StereoSequence seq =
      OpenSequenceArgument(args.sequence_dir, args.layout, args.rig_path, /*quiet=*/false);
  RunSettings settings;
  settings.body_frame = BodyFrameArgument(args.frame, seq, args.sequence_dir);
  SetFrameRange(seq, args.first, args.last, &settings);
  const RunGroundTruth gt = ReadRunGroundTruth(args.gt_path, settings.first, settings.last);
  CreateFolders(out_dir);

  InstallStopSignals();
  const Variant variants[] = {{"pnp", OdometryMode::kPnp, false},
                              {"ba", OdometryMode::kBa, false},
                              {"ba_refine", OdometryMode::kBa, true}};
  std::vector<PlotSeries> series;
  std::vector<Pose> gt_drawn;  // the ground truth paired with the runs' frames
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::printf("%-10s %8s %9s %9s %12s %8s %7s %5s\n", "variant", "frames", "ATE [m]", "drift %",
              "t_err %", "r_err", "fps", "lost");
  for (const Variant& v : variants) {
    OdometryOptions options = base;
    options.mode = v.mode;
    options.refine = v.refine;
    settings.label = v.name;
    const RunResult run = RunOdometry(seq, options, settings);
    if (run.interrupted_by != 0) return 128 + run.interrupted_by;
    if (!run.failure.empty()) throw InputError(run.failure);
    const std::string path = out_dir + "/" + v.name + ".txt";
    WriteKittiPoses(path, run.trajectory.poses);
    const PairedRun paired = PairRunWithGroundTruth(gt, run.trajectory);
    const TrajectoryEvaluation e = EvaluateTrajectory(paired.gt, paired.est, eval_options);
    std::printf("%-10s %8d %9.4f %9.3f %12.3f %8.4f %7.1f %5d\n", v.name, run.frames, e.ate.rmse_m,
                e.drift_pct, e.kitti.t_err_pct(), e.kitti.r_err_deg_per_100m(), run.fps(),
                run.lost_frames);
    nlohmann::ordered_json entry = EvaluationToJson(e);
    entry["variant"] = v.name;
    entry["trajectory"] = path;
    entry["fps"] = run.fps();
    entry["seconds"] = run.seconds;
    entry["keyframes"] = run.keyframes;
    entry["lost_frames"] = run.lost_frames;
    entry["backend"] = BackendStatsToJson(run.backend);
    runs.push_back(std::move(entry));
    series.push_back({v.name, paired.est, e.kitti.per_length});
    if (gt_drawn.empty()) gt_drawn = paired.gt;
  }
  std::printf("(r_err in deg/100 m; KITTI segment lengths as given by --lengths)\n");
  const nlohmann::ordered_json report = {{"sequence", seq.dir()}, {"runs", std::move(runs)}};
  WriteFileAtomically(out_dir + "/compare.json", JsonReportText(report));
  TrajectoryPlotOptions plot;
  plot.title = "pnp vs ba vs ba+refine: " + seq.dir();
  WritePlotImage(out_dir + "/compare.png", RenderTrajectoryPlot(gt_drawn, series, plot));
  std::printf("wrote %s/{pnp,ba,ba_refine}.txt, compare.json, compare.png\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace stereovo
