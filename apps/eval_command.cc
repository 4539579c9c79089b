// stereovo eval: KITTI devkit metric, ATE, RPE and drift of estimates against a ground truth.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "apps/commands.h"
#include "apps/sequence_runner.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/trajectory_metrics.h"
#include "core/eval/trajectory_plot.h"
#include "core/io/atomic_file.h"
#include "core/io/text_parsing.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

struct Estimate {
  std::string path;
  std::string label;
  size_t file_frames = 0;
  bool truncated = false;
  std::vector<Pose> poses;
  TrajectoryEvaluation evaluation;
};

std::string Stem(const std::string& path) { return std::filesystem::path(path).stem().string(); }

std::string Fixed(double value, int decimals) {
  if (!std::isfinite(value)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, value);
  return buf;
}

std::string JoinLengths(const std::vector<double>& lengths) {
  std::string out;
  for (const double l : lengths) {
    if (!out.empty()) out += ",";
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%g", l);
    out += buf;
  }
  return out;
}

void PrintTable(const std::string& gt_path, size_t gt_frames, const EvaluationOptions& options,
                const std::vector<Estimate>& estimates) {
  std::printf("ground truth: %s (%zu frames)\n", gt_path.c_str(), gt_frames);
  std::printf("KITTI segments: lengths %s m, one start every %d frames\n\n",
              JoinLengths(options.kitti.lengths_m).c_str(), options.kitti.step_frames);
  struct Row {
    const char* name;
    std::string (*value)(const TrajectoryEvaluation&);
  };
  const Row rows[] = {
      {"frames", [](const TrajectoryEvaluation& e) { return std::to_string(e.frames); }},
      {"path length [m]", [](const TrajectoryEvaluation& e) { return Fixed(e.path_length_m, 2); }},
      {"KITTI segments",
       [](const TrajectoryEvaluation& e) { return std::to_string(e.kitti.segment_count()); }},
      {"t_err [%]", [](const TrajectoryEvaluation& e) { return Fixed(e.kitti.t_err_pct(), 4); }},
      {"r_err [deg/100m]",
       [](const TrajectoryEvaluation& e) { return Fixed(e.kitti.r_err_deg_per_100m(), 4); }},
      {"ATE RMSE [m]", [](const TrajectoryEvaluation& e) { return Fixed(e.ate.rmse_m, 4); }},
      {"RPE trans RMSE [m]",
       [](const TrajectoryEvaluation& e) { return Fixed(e.rpe.trans_rmse_m, 4); }},
      {"RPE rot RMSE [deg]",
       [](const TrajectoryEvaluation& e) { return Fixed(e.rpe.rot_rmse_deg, 4); }},
      {"endpoint error [m]",
       [](const TrajectoryEvaluation& e) { return Fixed(e.endpoint_error_m, 4); }},
      {"drift [%]", [](const TrajectoryEvaluation& e) { return Fixed(e.drift_pct, 4); }},
  };
  std::vector<int> widths;
  for (const Estimate& e : estimates) {
    widths.push_back(std::max(12, static_cast<int>(e.label.size()) + 2));
  }
  std::printf("%-20s", "");
  for (size_t i = 0; i < estimates.size(); ++i) {
    std::printf("%*s", widths[i], estimates[i].label.c_str());
  }
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%-20s", row.name);
    for (size_t i = 0; i < estimates.size(); ++i) {
      std::printf("%*s", widths[i], row.value(estimates[i].evaluation).c_str());
    }
    std::printf("\n");
  }
}

nlohmann::ordered_json EstimateJson(const std::string& gt_path, const Estimate& e) {
  nlohmann::ordered_json out = {{"label", e.label},
                                {"gt", gt_path},
                                {"est", e.path},
                                {"est_file_frames", e.file_frames},
                                {"truncated", e.truncated}};
  out.update(EvaluationToJson(e.evaluation));
  return out;
}

nlohmann::ordered_json ReportJson(const std::string& gt_path, size_t gt_frames,
                                  const EvaluationOptions& options,
                                  const std::vector<Estimate>& estimates,
                                  const std::vector<FrameRange>& interpolated) {
  nlohmann::ordered_json report = EstimateJson(gt_path, estimates.front());
  report["gt_file_frames"] = gt_frames;
  // Stretches of the ground truth with a constant rotation rate (see ground_truth_check.h).
  nlohmann::ordered_json stretches = nlohmann::ordered_json::array();
  for (const FrameRange& r : interpolated) stretches.push_back({r.first, r.last});
  report["gt_constant_rate_frames"] = std::move(stretches);
  report["lengths_m"] = options.kitti.lengths_m;
  report["step_frames"] = options.kitti.step_frames;
  report["kitti_precision"] =
      options.kitti.precision == KittiPrecision::kDevkitFloat ? "devkit_float" : "double";
  if (estimates.size() > 1) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Estimate& e : estimates) list.push_back(EstimateJson(gt_path, e));
    report["estimates"] = std::move(list);
  }
  return report;
}

}  // namespace

int EvalCommand(const EvalArgs& args) {
  const std::string& gt_path = args.gt_path;
  const std::vector<std::string>& est_paths = args.est_paths;
  const std::vector<std::string>& labels = args.labels;
  if (!labels.empty() && labels.size() != est_paths.size()) {
    throw InputError("--label given " + std::to_string(labels.size()) + " times for " +
                     std::to_string(est_paths.size()) + " --est files");
  }
  EvaluationOptions options;
  if (!args.lengths_m.empty()) options.kitti.lengths_m = args.lengths_m;
  options.Validate();
  const bool allow_truncate = args.allow_truncate;
  if (args.json_path) CheckWritable(*args.json_path);
  if (args.plot_path) CheckWritable(*args.plot_path);

  const std::vector<Pose> gt = ReadTrajectory(gt_path).poses;
  const std::vector<FrameRange> interpolated = WarnAboutGroundTruth(gt_path, gt, 0);
  std::vector<Estimate> estimates;
  for (size_t i = 0; i < est_paths.size(); ++i) {
    Estimate e;
    e.path = est_paths[i];
    e.label = labels.empty() ? Stem(e.path) : labels[i];
    e.poses = ReadTrajectory(e.path).poses;
    e.file_frames = e.poses.size();
    if (e.poses.size() != gt.size()) {
      if (!allow_truncate) {
        throw InputError("frame count mismatch: ground truth " + gt_path + " has " +
                         std::to_string(gt.size()) + " poses, estimate " + e.path + " has " +
                         std::to_string(e.poses.size()) +
                         " (--allow-truncate evaluates the common prefix)");
      }
      const size_t common = std::min(gt.size(), e.poses.size());
      std::fprintf(stderr,
                   "stereovo eval: note: %s has %zu poses and %s has %zu; evaluating the first "
                   "%zu frames\n",
                   gt_path.c_str(), gt.size(), e.path.c_str(), e.poses.size(), common);
      e.poses.resize(common);
      e.truncated = true;
    }
    const std::vector<Pose> gt_part(gt.begin(), gt.begin() + e.poses.size());
    e.evaluation = EvaluateTrajectory(gt_part, e.poses, options);
    if (e.evaluation.kitti.segment_count() == 0) {
      std::fprintf(stderr,
                   "stereovo eval: warning: %s: no KITTI segments (ground-truth path %.2f m is "
                   "not longer than the shortest segment length); t_err and r_err are undefined\n",
                   e.path.c_str(), e.evaluation.path_length_m);
    }
    estimates.push_back(std::move(e));
  }

  PrintTable(gt_path, gt.size(), options, estimates);

  if (args.json_path) {
    WriteFileAtomically(*args.json_path, JsonReportText(ReportJson(gt_path, gt.size(), options,
                                                                   estimates, interpolated)));
  }
  if (args.plot_path) {
    std::vector<PlotSeries> series;
    for (const Estimate& e : estimates) {
      series.push_back({e.label, e.poses, e.evaluation.kitti.per_length});
    }
    WritePlotImage(*args.plot_path, RenderTrajectoryPlot(gt, series, TrajectoryPlotOptions()));
  }
  return kExitOk;
}

}  // namespace stereovo
