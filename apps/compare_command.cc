#include <cstdio>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/ground_truth_argument.h"
#include "apps/mode_comparison.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/io/atomic_file.h"
#include "core/io/loop_file.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

// pnp, ba and ba with the batch refinement, each with the configuration's other options; the
// loop closer (loops.enable) runs in the refinement only.
std::vector<ComparedMode> CompareModes(const OdometryOptions& base) {
  struct Variant {
    const char* name;
    OdometryMode mode;
    bool refine;
  };
  std::vector<ComparedMode> modes;
  for (const Variant& v :
       {Variant{"pnp", OdometryMode::kPnp, false}, Variant{"ba", OdometryMode::kBa, false},
        Variant{"ba_refine", OdometryMode::kBa, true}}) {
    OdometryOptions options = base;
    options.mode = v.mode;
    options.refine = v.refine;
    options.loops.enable = v.refine && base.loops.enable;
    modes.push_back({v.name, options});
  }
  return modes;
}

const ComparisonTable kCompareTable = {
    "variant",
    10,
    {{"frames", 8, 0, [](const ComparedRun& r) { return double(r.run.frames); }},
     {"ATE [m]", 9, 4, [](const ComparedRun& r) { return r.evaluation.ate.rmse_m; }},
     {"drift %", 9, 3, [](const ComparedRun& r) { return r.evaluation.drift_pct; }},
     {"t_err %", 12, 3, [](const ComparedRun& r) { return r.evaluation.kitti.t_err_pct(); }},
     {"r_err", 8, 4, [](const ComparedRun& r) { return r.evaluation.kitti.r_err_deg_per_100m(); }},
     {"fps", 7, 1, [](const ComparedRun& r) { return r.run.fps(); }},
     {"lost", 5, 0, [](const ComparedRun& r) { return double(r.run.lost_frames); }}}};

}  // namespace

int CompareCommand(const CompareArgs& args) {
  const std::string& out_dir = args.out_dir;
  OdometryOptions base = LoadOdometryOptions(args.config_path);
  if (args.loops) base.loops.enable = true;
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
  int interrupted_by = 0;
  const std::vector<ComparedRun> runs = RunComparison(
      seq, CompareModes(base), settings, gt, eval_options, kCompareTable, out_dir, &interrupted_by);
  if (interrupted_by != 0) return 128 + interrupted_by;
  std::printf("(r_err in deg/100 m; KITTI segment lengths as given by --lengths)\n");
  nlohmann::ordered_json entries = nlohmann::ordered_json::array();
  for (const ComparedRun& r : runs) {
    nlohmann::ordered_json entry = ComparedRunJson(r, "variant");
    entry["seconds"] = r.run.seconds;
    entry["keyframes"] = r.run.keyframes;
    entry["lost_frames"] = r.run.lost_frames;
    entry["backend"] = BackendStatsToJson(r.run.backend);
    entries.push_back(std::move(entry));
  }
  const nlohmann::ordered_json report = {{"sequence", seq.dir()}, {"runs", std::move(entries)}};
  WriteFileAtomically(out_dir + "/compare.json", JsonReportText(report));
  WriteComparisonPlot(out_dir + "/compare.png", "pnp vs ba vs ba+refine: " + seq.dir(), runs);
  std::printf("wrote %s/{pnp,ba,ba_refine}.txt, compare.json, compare.png\n", out_dir.c_str());
  if (base.loops.enable) {
    const std::vector<LoopClosure>& loops = runs.back().run.loops;
    WriteLoopFile(out_dir + "/ba_refine.loops.txt", LoopFileEntries(loops));
    std::printf("wrote %s/ba_refine.loops.txt (%zu loops)\n", out_dir.c_str(), loops.size());
  }
  return kExitOk;
}

}  // namespace stereovo
