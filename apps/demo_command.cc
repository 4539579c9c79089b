#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/mode_argument.h"
#include "apps/mode_comparison.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/io/atomic_file.h"
#include "core/io/kitti_layout.h"
#include "core/util/error.h"
#include "synth/options.h"
#include "synth/sequence_writer.h"

namespace stereovo {

namespace {

// The rendering options of --frames and --seed, checked.
SyntheticSequenceOptions DemoSequenceOptions(const DemoArgs& args) {
  SyntheticSequenceOptions synth;
  synth.frames = args.frames;
  if (synth.frames < 10) throw InputError("--frames must be at least 10");
  if (args.seed) {
    if (*args.seed < 0) throw InputError("--seed must be >= 0");
    synth.world.seed = static_cast<uint64_t>(*args.seed);
  }
  synth.Validate();
  return synth;
}

const ComparisonTable kDemoTable = {
    "mode",
    5,
    {{"frames", 7, 0, [](const ComparedRun& r) { return double(r.run.frames); }},
     {"fps", 7, 1, [](const ComparedRun& r) { return r.run.fps(); }},
     {"t_err %", 9, 3, [](const ComparedRun& r) { return r.evaluation.kitti.t_err_pct(); }},
     {"r_err", 12, 4, [](const ComparedRun& r) { return r.evaluation.kitti.r_err_deg_per_100m(); }},
     {"ATE m", 9, 3, [](const ComparedRun& r) { return r.evaluation.ate.rmse_m; }},
     {"drift %", 9, 3, [](const ComparedRun& r) { return r.evaluation.drift_pct; }},
     {"lost", 5, 0, [](const ComparedRun& r) { return double(r.run.lost_frames); }}}};

}  // namespace

int DemoCommand(const DemoArgs& args) {
  const std::string& out_dir = args.out_dir;
  const OdometryOptions base = LoadOdometryOptions(args.config_path);
  const SyntheticSequenceOptions synth = DemoSequenceOptions(args);
  CreateFolders(out_dir);

  std::printf("rendering %d synthetic stereo frames ...\n", synth.frames);
  std::fflush(stdout);
  const SyntheticSequenceInfo info = WriteSyntheticSequence(out_dir + "/synthetic", synth);
  std::printf("rendered in %.1f s -> %s\n", info.render_seconds, info.sequence_dir.c_str());
  const StereoSequence seq = OpenKittiSequence(info.sequence_dir);
  RunGroundTruth gt;
  gt.path = info.poses_path;
  gt.trajectory.poses = ReadKittiPoses(info.poses_path);

  InstallStopSignals();
  EvaluationOptions eval_options;
  eval_options.kitti.lengths_m = {25, 50, 75, 100, 150, 200};  // the drive is a few hundred m
  std::vector<ComparedMode> modes;
  for (const OdometryMode m : {OdometryMode::kPnp, OdometryMode::kBa}) {
    OdometryOptions options = base;
    SelectOdometryMode(m, /*refine_flag=*/false, args.config_path, /*quiet=*/false, &options);
    modes.push_back({ToName(m), options});
  }
  std::printf("\n");
  int interrupted_by = 0;
  const std::vector<ComparedRun> runs = RunComparison(seq, modes, RunSettings(), gt, eval_options,
                                                      kDemoTable, out_dir, &interrupted_by);
  if (interrupted_by != 0) return 128 + interrupted_by;
  std::printf(
      "(synthetic drive of %.0f m; t_err/r_err over %s m segments; r_err in deg/100 m)\n",
      EvaluateTrajectory(gt.trajectory.poses, gt.trajectory.poses, eval_options).path_length_m,
      "25-200");

  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const ComparedRun& r : runs) {
    nlohmann::ordered_json entry = ComparedRunJson(r, "mode");
    entry["keyframes"] = r.run.keyframes;
    entry["lost_frames"] = r.run.lost_frames;
    entry["stages"] = StageTimesToJson(r.run.times);
    entries.push_back(std::move(entry));
  }
  const nlohmann::ordered_json report = {{"sequence", info.sequence_dir},
                                         {"ground_truth", info.poses_path},
                                         {"render_seconds", info.render_seconds},
                                         {"runs", std::move(entries)}};
  WriteFileAtomically(out_dir + "/report.json", JsonReportText(report));
  WriteComparisonPlot(out_dir + "/top_view.png",
                      "StereoVO demo: synthetic drive, exact ground truth", runs);
  std::printf("wrote %s/{pnp,ba}.txt, report.json, top_view.png\n", out_dir.c_str());
  return kExitOk;
}

}  // namespace stereovo
