#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/mode_argument.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/eval/trajectory_plot.h"
#include "core/io/atomic_file.h"
#include "core/io/kitti_layout.h"
#include "core/util/error.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"

namespace stereovo {

int DemoCommand(const DemoArgs& args) {
  const std::string& out_dir = args.out_dir;
  const OdometryOptions base = LoadOdometryOptions(args.config_path);
  SyntheticSequenceOptions synth;
  synth.frames = args.frames;
  if (synth.frames < 10) throw InputError("--frames must be at least 10");
  if (args.seed) {
    if (*args.seed < 0) throw InputError("--seed must be >= 0");
    synth.world.seed = static_cast<uint64_t>(*args.seed);
  }
  synth.Validate();
  CreateFolders(out_dir);

  std::printf("rendering %d synthetic stereo frames ...\n", synth.frames);
  std::fflush(stdout);
  const SyntheticSequenceInfo info = WriteSyntheticSequence(out_dir + "/synthetic", synth);
  std::printf("rendered in %.1f s -> %s\n", info.render_seconds, info.sequence_dir.c_str());
  const StereoSequence seq = OpenKittiSequence(info.sequence_dir);
  const std::vector<Pose> gt = ReadKittiPoses(info.poses_path);

  InstallStopSignals();
  EvaluationOptions eval_options;
  eval_options.kitti.lengths_m = {25, 50, 75, 100, 150, 200};  // the drive is a few hundred m
  std::vector<PlotSeries> series;
  nlohmann::ordered_json runs = nlohmann::ordered_json::array();
  std::vector<std::string> lines;
  for (const OdometryMode m : {OdometryMode::kPnp, OdometryMode::kBa}) {
    const char* mode = ToName(m);
    OdometryOptions options = base;
    SelectOdometryMode(m, /*refine_flag=*/false, args.config_path, /*quiet=*/false, &options);
    RunSettings settings;
    settings.label = mode;
    const RunResult run = RunOdometry(seq, options, settings);
    if (run.interrupted_by != 0) return 128 + run.interrupted_by;
    if (!run.failure.empty()) throw InputError(run.failure);
    const std::string path = out_dir + "/" + mode + ".txt";
    WriteKittiPoses(path, run.trajectory.poses);
    const TrajectoryEvaluation e = EvaluateTrajectory(gt, run.trajectory.poses, eval_options);
    char line[256];
    std::snprintf(line, sizeof(line), "%-5s %7d %7.1f %9.3f %12.4f %9.3f %9.3f %5d", mode,
                  run.frames, run.fps(), e.kitti.t_err_pct(), e.kitti.r_err_deg_per_100m(),
                  e.ate.rmse_m, e.drift_pct, run.lost_frames);
    lines.push_back(line);
    nlohmann::ordered_json entry = EvaluationToJson(e);
    entry["mode"] = mode;
    entry["trajectory"] = path;
    entry["fps"] = run.fps();
    entry["keyframes"] = run.keyframes;
    entry["lost_frames"] = run.lost_frames;
    entry["stages"] = StageTimesToJson(run.times);
    runs.push_back(std::move(entry));
    series.push_back({mode, run.trajectory.poses, e.kitti.per_length});
  }
  std::printf("\n%-5s %7s %7s %9s %12s %9s %9s %5s\n", "mode", "frames", "fps", "t_err %", "r_err",
              "ATE m", "drift %", "lost");
  for (const std::string& l : lines) std::printf("%s\n", l.c_str());
  std::printf("(synthetic drive of %.0f m; t_err/r_err over %s m segments; r_err in deg/100 m)\n",
              EvaluateTrajectory(gt, gt, eval_options).path_length_m, "25-200");

  const nlohmann::ordered_json report = {{"sequence", info.sequence_dir},
                                         {"ground_truth", info.poses_path},
                                         {"render_seconds", info.render_seconds},
                                         {"runs", std::move(runs)}};
  WriteFileAtomically(out_dir + "/report.json", JsonReportText(report));
  TrajectoryPlotOptions plot;
  plot.title = "StereoVO demo: synthetic drive, exact ground truth";
  WritePlotImage(out_dir + "/top_view.png", RenderTrajectoryPlot(gt, series, plot));
  std::printf("wrote %s/{pnp,ba}.txt, report.json, top_view.png\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace stereovo
