// stereovo eval: KITTI devkit metric, ATE, RPE and drift of estimates against a ground truth,
// paired frame by frame or by timestamp.
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "apps/commands.h"
#include "apps/ground_truth_argument.h"
#include "core/config/text_parsing.h"
#include "core/eval/evaluation_json.h"
#include "core/eval/ground_truth_pairing.h"
#include "core/eval/trajectory_association.h"
#include "core/eval/trajectory_metrics.h"
#include "core/eval/trajectory_plot.h"
#include "core/io/atomic_file.h"
#include "core/io/loop_file.h"
#include "core/io/trajectory_io.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

// How an estimate's poses are paired with the ground truth's.
enum class Pairing { kAuto, kTime, kIndex };
constexpr std::array<EnumName<Pairing>, 3> EnumNames(Pairing) {
  return {{{Pairing::kAuto, "auto"}, {Pairing::kTime, "time"}, {Pairing::kIndex, "index"}}};
}

struct Estimate {
  std::string path;
  std::string label;
  size_t file_frames = 0;
  bool truncated = false;
  Pairing pairing = Pairing::kIndex;  // kTime or kIndex: how it was paired
  double max_time_diff_s = 0.0;       // of the time association
  std::vector<int> gt_indices;        // the ground-truth pose of each evaluated pose
  std::vector<int> est_indices;       // the line (from 0) of the file of each evaluated pose
  std::vector<Pose> poses;            // the evaluated poses, in time order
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

const char* AlignmentDescription(TrajectoryAlignment alignment) {
  switch (alignment) {
    case TrajectoryAlignment::kSe3:
      return "se3 (Umeyama: rotation and translation)";
    case TrajectoryAlignment::kSim3:
      return "sim3 (Umeyama: rotation, translation and scale)";
    case TrajectoryAlignment::kNone:
      return "none (first poses made to coincide)";
  }
  return "?";
}

void PrintTable(const std::string& gt_path, size_t gt_frames, const EvaluationOptions& options,
                const std::vector<Estimate>& estimates) {
  std::printf("ground truth: %s (%zu frames)\n", gt_path.c_str(), gt_frames);
  std::printf("KITTI segments: lengths %s m, one start every %d frames\n",
              JoinLengths(options.kitti.lengths_m).c_str(), options.kitti.step_frames);
  std::printf("ATE alignment: %s\n\n", AlignmentDescription(options.alignment));
  struct Row {
    const char* name;
    std::string (*value)(const Estimate&);
  };
  std::vector<Row> rows = {
      {"paired by", [](const Estimate& e) { return std::string(ToName(e.pairing)); }},
      {"frames", [](const Estimate& e) { return std::to_string(e.evaluation.frames); }},
      {"path length [m]", [](const Estimate& e) { return Fixed(e.evaluation.path_length_m, 2); }},
      {"KITTI segments",
       [](const Estimate& e) { return std::to_string(e.evaluation.kitti.segment_count()); }},
      {"t_err [%]", [](const Estimate& e) { return Fixed(e.evaluation.kitti.t_err_pct(), 4); }},
      {"r_err [deg/100m]",
       [](const Estimate& e) { return Fixed(e.evaluation.kitti.r_err_deg_per_100m(), 4); }},
      {"ATE RMSE [m]", [](const Estimate& e) { return Fixed(e.evaluation.ate.rmse_m, 4); }},
  };
  if (options.alignment == TrajectoryAlignment::kSim3) {
    rows.push_back(
        {"ATE scale", [](const Estimate& e) { return Fixed(e.evaluation.ate.scale, 6); }});
  }
  const std::vector<Row> rpe_rows = {
      {"RPE 1f trans RMSE [m]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe.trans_rmse_m, 4); }},
      {"RPE 1f rot RMSE [deg]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe.rot_rmse_deg, 4); }},
      {"RPE 1m trans RMSE [m]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe_1m.trans_rmse_m, 4); }},
      {"RPE 1m rot RMSE [deg]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe_1m.rot_rmse_deg, 4); }},
      {"RPE 1s trans RMSE [m]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe_1s.trans_rmse_m, 4); }},
      {"RPE 1s rot RMSE [deg]",
       [](const Estimate& e) { return Fixed(e.evaluation.rpe_1s.rot_rmse_deg, 4); }},
      {"endpoint error [m]",
       [](const Estimate& e) { return Fixed(e.evaluation.endpoint_error_m, 4); }},
      {"drift [%]", [](const Estimate& e) { return Fixed(e.evaluation.drift_pct, 4); }},
  };
  rows.insert(rows.end(), rpe_rows.begin(), rpe_rows.end());
  std::vector<int> widths;
  for (const Estimate& e : estimates) {
    widths.push_back(std::max(12, static_cast<int>(e.label.size()) + 2));
  }
  std::printf("%-22s", "");
  for (size_t i = 0; i < estimates.size(); ++i) {
    std::printf("%*s", widths[i], estimates[i].label.c_str());
  }
  std::printf("\n");
  for (const Row& row : rows) {
    std::printf("%-22s", row.name);
    for (size_t i = 0; i < estimates.size(); ++i) {
      std::printf("%*s", widths[i], row.value(estimates[i]).c_str());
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
  out["paired_by"] = ToName(e.pairing);
  out["associated_poses"] = e.evaluation.frames;
  out["association_max_diff_s"] = e.max_time_diff_s;
  return out;
}

nlohmann::ordered_json ReportJson(const EvalArgs& args, const std::string& gt_file,
                                  size_t gt_frames, const EvaluationOptions& options,
                                  const TimeAssociationOptions& association,
                                  const std::vector<Estimate>& estimates,
                                  const std::vector<FrameRange>& interpolated) {
  nlohmann::ordered_json report = EstimateJson(args.gt_path, estimates.front());
  report["gt_file_frames"] = gt_frames;
  // Stretches of the ground truth with a constant rotation rate (see ground_truth_check.h).
  nlohmann::ordered_json stretches = nlohmann::ordered_json::array();
  for (const FrameRange& r : interpolated) stretches.push_back({r.first, r.last});
  report["gt_constant_rate_frames"] = std::move(stretches);
  report["lengths_m"] = options.kitti.lengths_m;
  report["step_frames"] = options.kitti.step_frames;
  report["kitti_precision"] =
      options.kitti.precision == KittiPrecision::kDevkitFloat ? "devkit_float" : "double";
  report["gt_file"] = gt_file;
  report["gt_times"] =
      args.gt_times_path ? nlohmann::ordered_json(*args.gt_times_path) : nlohmann::ordered_json();
  report["associate"] = args.associate;
  report["t_max_diff_s"] = association.max_diff_s;
  report["t_offset_s"] = association.offset_s;
  report["align"] = ToName(options.alignment);
  if (estimates.size() > 1) {
    nlohmann::ordered_json list = nlohmann::ordered_json::array();
    for (const Estimate& e : estimates) list.push_back(EstimateJson(args.gt_path, e));
    report["estimates"] = std::move(list);
  }
  return report;
}

// Pairs the estimate with the ground truth by timestamp; fills e->gt_indices and e->poses.
void PairEstimateByTime(const std::string& gt_path, const Trajectory& gt, const Trajectory& est,
                        const TimeAssociationOptions& options, Estimate* e) {
  const GroundTruthPairs pairs = PairByTime(gt, est, options);
  if (pairs.size() < 2) {
    char buf[200];
    std::snprintf(buf, sizeof(buf),
                  "%zu of %zu poses are within --t-max-diff %g s of a ground-truth time "
                  "(--t-offset %g s); at least 2 are needed",
                  pairs.size(), est.size(), options.max_diff_s, options.offset_s);
    throw InputError(e->path + ": " + buf + " (ground truth " + gt_path + ")");
  }
  e->gt_indices = pairs.gt;
  e->est_indices = pairs.est;
  for (const int k : pairs.est) e->poses.push_back(est.poses[k]);
  e->max_time_diff_s = pairs.max_time_diff_s;
  std::fprintf(stderr,
               "stereovo eval: %s: %zu of %zu poses associated by time with %s (largest "
               "difference %.6f s)\n",
               e->path.c_str(), pairs.size(), est.size(), gt_path.c_str(), e->max_time_diff_s);
}

// Pairs pose i with ground-truth pose i, as the KITTI devkit does; fills e->gt_indices and
// e->poses.
void PairEstimateByIndex(const std::string& gt_path, const Trajectory& gt, const Trajectory& est,
                         bool allow_truncate, Estimate* e) {
  size_t count = est.size();
  if (est.size() != gt.size()) {
    if (!allow_truncate) {
      throw InputError("frame count mismatch: ground truth " + gt_path + " has " +
                       std::to_string(gt.size()) + " poses, estimate " + e->path + " has " +
                       std::to_string(est.size()) +
                       " (--allow-truncate evaluates the common prefix)");
    }
    count = std::min(gt.size(), est.size());
    std::fprintf(stderr,
                 "stereovo eval: note: %s has %zu poses and %s has %zu; evaluating the first "
                 "%zu frames\n",
                 gt_path.c_str(), gt.size(), e->path.c_str(), est.size(), count);
    e->truncated = true;
  }
  const GroundTruthPairs pairs = PairByIndex(0, static_cast<int>(count));
  e->gt_indices = pairs.gt;
  e->est_indices = pairs.est;
  for (const int k : pairs.est) e->poses.push_back(est.poses[k]);
}

// Each estimate is drawn with its first evaluated pose on the ground truth's (for KITTI files,
// both the identity: the poses as they are). The ground truth is drawn whole, or over the time
// the estimates cover when all are paired by time. `first_loops` (pairs of evaluated poses) are
// marked on the first estimate.
void WritePlot(const std::string& path, const std::vector<Pose>& gt,
               const std::vector<Estimate>& estimates,
               const std::vector<std::pair<int, int>>& first_loops) {
  bool all_by_time = true;
  int gt_first = static_cast<int>(gt.size()) - 1;
  int gt_last = 0;
  std::vector<PlotSeries> series;
  for (const Estimate& e : estimates) {
    all_by_time = all_by_time && e.pairing == Pairing::kTime;
    const auto [lo, hi] = std::minmax_element(e.gt_indices.begin(), e.gt_indices.end());
    gt_first = std::min(gt_first, *lo);
    gt_last = std::max(gt_last, *hi);
    Pose place = Pose::Identity();
    place.matrix() = gt[e.gt_indices.front()].matrix() * e.poses.front().matrix().inverse();
    std::vector<Pose> placed;
    for (const Pose& T : e.poses) placed.push_back(place * T);
    series.push_back({e.label, std::move(placed), e.evaluation.kitti.per_length});
  }
  series.front().loops = first_loops;
  const std::vector<Pose> gt_drawn =
      all_by_time ? std::vector<Pose>(gt.begin() + gt_first, gt.begin() + gt_last + 1) : gt;
  WritePlotImage(path, RenderTrajectoryPlot(gt_drawn, series, TrajectoryPlotOptions()));
}

// The flags that say how to evaluate, checked.
struct EvalSetup {
  EvaluationOptions options;
  Pairing pairing = Pairing::kAuto;
  TimeAssociationOptions association;
};

EvalSetup ReadEvalFlags(const EvalArgs& args) {
  if (!args.labels.empty() && args.labels.size() != args.est_paths.size()) {
    throw InputError("--label given " + std::to_string(args.labels.size()) + " times for " +
                     std::to_string(args.est_paths.size()) + " --est files");
  }
  EvalSetup setup;
  if (!args.lengths_m.empty()) setup.options.kitti.lengths_m = args.lengths_m;
  if (!FromName(args.align, &setup.options.alignment)) {
    throw InputError("--align must be se3, sim3 or none, got '" + args.align + "'");
  }
  setup.options.Validate();
  if (!FromName(args.associate, &setup.pairing)) {
    throw InputError("--associate must be auto, time or index, got '" + args.associate + "'");
  }
  setup.association.max_diff_s = args.t_max_diff_s;
  setup.association.offset_s = args.t_offset_s;
  setup.association.Validate();
  return setup;
}

struct EvalGroundTruth {
  std::string path;  // the file read
  Trajectory trajectory;
  std::vector<int64_t> times_ns;  // empty without times
};

// The ground truth of --gt (ReadGroundTruth), with the times of --gt-times.
EvalGroundTruth ReadEvalGroundTruth(const EvalArgs& args) {
  EvalGroundTruth gt;
  gt.trajectory = ReadGroundTruth(args.gt_path, &gt.path);
  if (args.gt_times_path) {
    if (gt.trajectory.has_timestamps()) {
      throw InputError("--gt-times " + *args.gt_times_path + ": the ground truth " + gt.path +
                       " has timestamps of its own");
    }
    ReadTimesInto(*args.gt_times_path, &gt.trajectory);
  }
  if (gt.trajectory.has_timestamps()) gt.times_ns = TimestampsInNs(gt.trajectory);
  return gt;
}

// Pairs the estimate with the ground truth as `setup.pairing` says (auto: by time when both have
// times); fills e->pairing, e->gt_indices and e->poses. Returns the times of the paired poses
// (for the 1-second RPE), empty when neither has times.
std::vector<int64_t> PairEstimate(const EvalGroundTruth& ground_truth, const Trajectory& est,
                                  const EvalSetup& setup, bool allow_truncate, Estimate* e) {
  const std::string& gt_path = ground_truth.path;
  const Trajectory& gt = ground_truth.trajectory;
  const std::vector<int64_t>& gt_ns = ground_truth.times_ns;
  const Pairing pairing = setup.pairing;
  if (pairing == Pairing::kTime) {
    if (!gt.has_timestamps()) {
      throw InputError("--associate time: the ground truth " + gt_path +
                       " has no timestamps (give a KITTI pose file its times.txt with "
                       "--gt-times)");
    }
    if (!est.has_timestamps()) {
      throw InputError("--associate time: " + e->path + " has no timestamps (KITTI format)");
    }
  }
  const bool by_time = pairing == Pairing::kTime ||
                       (pairing == Pairing::kAuto && gt.has_timestamps() && est.has_timestamps());
  std::vector<int64_t> times_ns;
  if (by_time) {
    e->pairing = Pairing::kTime;
    PairEstimateByTime(gt_path, gt, est, setup.association, e);
    for (const int g : e->gt_indices) times_ns.push_back(gt_ns[g]);
    return times_ns;
  }
  e->pairing = Pairing::kIndex;
  if (pairing == Pairing::kAuto && est.has_timestamps()) {
    std::fprintf(stderr,
                 "stereovo eval: note: %s has no timestamps; pairing %s with it line by line "
                 "(--gt-times gives a KITTI ground truth its times.txt)\n",
                 gt_path.c_str(), e->path.c_str());
  }
  PairEstimateByIndex(gt_path, gt, est, allow_truncate, e);
  const std::vector<int64_t> source =
      gt.has_timestamps() ? gt_ns
                          : (est.has_timestamps() ? TimestampsInNs(est) : std::vector<int64_t>());
  if (!source.empty()) times_ns.assign(source.begin(), source.begin() + e->poses.size());
  return times_ns;
}

// Reads, pairs and evaluates the estimate in file `path`.
Estimate EvaluateEstimate(const std::string& path, const std::string& label,
                          const EvalGroundTruth& gt, const EvalSetup& setup, bool allow_truncate) {
  Estimate e;
  e.path = path;
  e.label = label;
  const Trajectory est = ReadTrajectory(e.path);
  e.file_frames = est.size();
  const std::vector<int64_t> times_ns = PairEstimate(gt, est, setup, allow_truncate, &e);
  std::vector<Pose> gt_part;
  for (const int g : e.gt_indices) gt_part.push_back(gt.trajectory.poses[g]);
  e.evaluation = EvaluateTrajectory(gt_part, e.poses, times_ns, setup.options);
  if (e.evaluation.kitti.segment_count() == 0) {
    std::fprintf(stderr,
                 "stereovo eval: warning: %s: no KITTI segments (ground-truth path %.2f m is "
                 "not longer than the shortest segment length); t_err and r_err are undefined\n",
                 e.path.c_str(), e.evaluation.path_length_m);
  }
  return e;
}

// The loops of a run's loops file (--loops), those of them drawn on the first estimate, and their
// relative poses against the ground truth's.
struct EvalLoops {
  std::string path;
  std::vector<LoopFileEntry> entries;
  std::vector<std::pair<int, int>> drawn;  // index pairs into the estimate's evaluated poses
  std::vector<size_t> drawn_entries;       // the entry of each drawn loop
  // Per drawn loop: how far its T_a_b is from the ground truth's relative pose of its frames.
  std::vector<double> error_m;
  std::vector<double> error_deg;
  size_t Wrong() const;  // beyond kWrongLoopM or kWrongLoopDeg
};

// A loop further than this from the ground truth's relative pose counts as wrong (issue 29).
constexpr double kWrongLoopM = 0.3;
constexpr double kWrongLoopDeg = 1.0;

size_t EvalLoops::Wrong() const {
  size_t wrong = 0;
  for (size_t i = 0; i < error_m.size(); ++i) {
    wrong += error_m[i] > kWrongLoopM || error_deg[i] > kWrongLoopDeg ? 1 : 0;
  }
  return wrong;
}

// Compares each drawn loop's relative pose with the ground truth's between its two frames.
void CheckLoops(const Estimate& e, const std::vector<Pose>& gt, EvalLoops* loops) {
  for (size_t d = 0; d < loops->drawn.size(); ++d) {
    const LoopFileEntry& loop = loops->entries[loops->drawn_entries[d]];
    const auto [a, b] = loops->drawn[d];
    const Pose truth = gt[static_cast<size_t>(e.gt_indices[static_cast<size_t>(a)])].inverse() *
                       gt[static_cast<size_t>(e.gt_indices[static_cast<size_t>(b)])];
    const Pose delta = truth.inverse() * loop.T_a_b;
    loops->error_m.push_back(delta.translation().norm());
    loops->error_deg.push_back(RotationAngle(delta.linear()) * 180.0 / M_PI);
  }
}

// One line: the loops' worst errors against the ground truth and how many are wrong.
void PrintLoopCheck(const EvalLoops& loops) {
  if (loops.error_m.empty()) return;
  const double worst_m = *std::max_element(loops.error_m.begin(), loops.error_m.end());
  const double worst_deg = *std::max_element(loops.error_deg.begin(), loops.error_deg.end());
  std::printf(
      "loops against the ground truth: worst %.3f m, %.3f deg; %zu beyond %.1f m or "
      "%.0f deg\n",
      worst_m, worst_deg, loops.Wrong(), kWrongLoopM, kWrongLoopDeg);
}

// Maps the loops' frame indices (lines of the estimate's file) to the estimate's evaluated poses
// into loops->drawn (and drawn_entries). A frame beyond the file is bad input (the loops file of
// another run); a loop whose frame was left out of the evaluation (not associated by time, or
// truncated) is not drawn, with a note.
void PlaceLoops(const Estimate& e, EvalLoops* loops) {
  std::vector<int> evaluated_index(e.file_frames, -1);
  for (size_t k = 0; k < e.est_indices.size(); ++k) {
    evaluated_index[e.est_indices[k]] = static_cast<int>(k);
  }
  size_t left_out = 0;
  for (size_t i = 0; i < loops->entries.size(); ++i) {
    const LoopFileEntry& loop = loops->entries[i];
    if (static_cast<size_t>(loop.frame_b) >= e.file_frames) {
      throw InputError(loops->path + ": loop " + std::to_string(i + 1) + " joins frames " +
                       std::to_string(loop.frame_a) + " and " + std::to_string(loop.frame_b) +
                       ", but the estimate " + e.path + " has " + std::to_string(e.file_frames) +
                       " poses (frames 0-" + std::to_string(e.file_frames - 1) + ")");
    }
    const int a = evaluated_index[loop.frame_a];
    const int b = evaluated_index[loop.frame_b];
    if (a < 0 || b < 0) {
      ++left_out;
      continue;
    }
    loops->drawn.emplace_back(a, b);
    loops->drawn_entries.push_back(i);
  }
  if (left_out > 0) {
    std::fprintf(stderr,
                 "stereovo eval: note: %s: %zu of %zu loops join a frame that is not among the "
                 "evaluated poses of %s and are not drawn\n",
                 loops->path.c_str(), left_out, loops->entries.size(), e.path.c_str());
  }
}

}  // namespace

int EvalCommand(const EvalArgs& args) {
  const EvalSetup setup = ReadEvalFlags(args);
  if (args.json_path) CheckWritable(*args.json_path);
  if (args.plot_path) CheckWritable(*args.plot_path);
  EvalLoops loops;
  if (args.loops_path) {
    loops.path = *args.loops_path;
    loops.entries = ReadLoopFile(loops.path);
  }

  const EvalGroundTruth gt = ReadEvalGroundTruth(args);
  const std::vector<FrameRange> interpolated =
      WarnAboutGroundTruth(gt.path, gt.trajectory.poses, 0);
  std::vector<Estimate> estimates;
  for (size_t i = 0; i < args.est_paths.size(); ++i) {
    const std::string& path = args.est_paths[i];
    estimates.push_back(EvaluateEstimate(path, args.labels.empty() ? Stem(path) : args.labels[i],
                                         gt, setup, args.allow_truncate));
  }

  if (args.loops_path) {
    PlaceLoops(estimates.front(), &loops);
    CheckLoops(estimates.front(), gt.trajectory.poses, &loops);
  }

  const size_t gt_frames = gt.trajectory.size();
  PrintTable(gt.path, gt_frames, setup.options, estimates);
  if (args.loops_path) {
    std::printf("\nloops: %zu in %s, %zu drawn on %s\n", loops.entries.size(), loops.path.c_str(),
                loops.drawn.size(), estimates.front().label.c_str());
    PrintLoopCheck(loops);
  }
  if (args.json_path) {
    nlohmann::ordered_json report = ReportJson(args, gt.path, gt_frames, setup.options,
                                               setup.association, estimates, interpolated);
    if (args.loops_path) {
      report["loops_file"] = loops.path;
      report["loops"] = loops.entries.size();
      report["loops_drawn"] = loops.drawn.size();
      report["loop_errors_m"] = loops.error_m;
      report["loop_errors_deg"] = loops.error_deg;
      report["loops_wrong"] = loops.Wrong();
    }
    WriteFileAtomically(*args.json_path, JsonReportText(report));
  }
  if (args.plot_path) WritePlot(*args.plot_path, gt.trajectory.poses, estimates, loops.drawn);
  return kExitOk;
}

}  // namespace stereovo
