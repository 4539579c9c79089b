#include "apps/sequence_runner.h"

#include <unistd.h>

#include <cstdio>
#include <string>

#include "core/io/sequence_layout.h"
#include "core/util/error.h"
#include "core/util/ordered_prefetcher.h"

namespace stereovo {

namespace {
// With two threads allowed: frames decoded and extracted ahead of the one being tracked, and
// the threads doing it (each also extracts its right image on a thread of its own). The depth
// lets extraction run on while tracking waits for a window solve.
constexpr int kFramesAhead = 6;
constexpr int kPrefetchWorkers = 2;
volatile std::sig_atomic_t g_stop_signal = 0;
void OnStopSignal(int sig) { g_stop_signal = sig; }
}  // namespace

void InstallStopSignals() {
  std::signal(SIGINT, OnStopSignal);
  std::signal(SIGTERM, OnStopSignal);
}

StereoSequence OpenSequenceArgument(const std::string& dir, const std::string& layout_name,
                                    const std::string& rig_path, bool quiet) {
  SequenceLayout layout = SequenceLayout::kAuto;
  if (!FromName(layout_name, &layout)) throw InputError("--layout: unknown '" + layout_name + "'");
  StereoSequence sequence = OpenSequence(dir, layout, rig_path);
  if (!quiet) {
    for (const std::string& w : sequence.warnings())
      std::fprintf(stderr, "warning: %s\n", w.c_str());
  }
  if (!sequence.has_times_file() && !quiet) {
    std::fprintf(stderr, "warning: %s/times.txt is missing; assuming 0.1 s between frames\n",
                 dir.c_str());
  }
  return sequence;
}

void SetFrameRange(const StereoSequence& sequence, int first, std::optional<int> last,
                   RunSettings* settings) {
  const int n = static_cast<int>(sequence.size());
  settings->first = first;
  settings->last = last.value_or(n - 1);
  if (settings->first < 0 || settings->first >= n) {
    throw InputError("--first must be in [0, " + std::to_string(n - 1) + "]");
  }
  if (settings->last < settings->first || settings->last >= n) {
    throw InputError("--last must be in [" + std::to_string(settings->first) + ", " +
                     std::to_string(n - 1) + "]");
  }
}

bool BodyFrameArgument(const std::string& frame, const StereoSequence& sequence,
                       const std::string& dir) {
  const bool body_frame = frame == "body";
  if (body_frame && !sequence.T_body_cam0()) {
    throw InputError("--frame body: " + dir +
                     " has no body frame (EuRoC's T_BS, or a camchain's T_cam_imu)");
  }
  return body_frame;
}

std::string ProgressLine(const std::string& label, int frames, int total, double fps,
                         const Odometry& odometry, bool tty) {
  const std::string prefix = label.empty() ? "" : label + " ";
  const OdometryOptions& options = odometry.options();
  // With the batch refinement: how many keyframes its blocks have refined so far.
  const std::string refined =
      options.mode == OdometryMode::kBa && options.refine
          ? ", refined " + std::to_string(odometry.backend_stats().refine.keyframes)
          : "";
  char line[256];
  if (tty) {
    std::snprintf(line, sizeof(line), "\r%s[%5d/%5d] %6.1f fps, keyframes %d, lost %d%s",
                  prefix.c_str(), frames, total, fps, odometry.num_keyframes(),
                  odometry.lost_frames(), refined.c_str());
  } else {
    std::snprintf(line, sizeof(line), "%s[%d/%d] %.1f fps, keyframes %d, lost %d%s\n",
                  prefix.c_str(), frames, total, fps, odometry.num_keyframes(),
                  odometry.lost_frames(), refined.c_str());
  }
  return line;
}

namespace {

// A frame read and its features extracted, ahead of the frame being tracked (on other threads
// when two are allowed): extraction depends on the frame alone, so the results are the same.
// The images are not needed after extraction.
struct PreparedFrame {
  double timestamp = 0.0;
  StereoFeatures features;
  std::vector<RowOffset> row_offsets;  // when the frame is one the rectification check measures
  StageTimes times;
};

PreparedFrame PrepareFrame(const StereoSequence& sequence, const Frontend& frontend, int index,
                           bool measure_row_offsets) {
  PreparedFrame p;
  const StereoFrame frame = sequence.Read(static_cast<size_t>(index), &p.times);
  p.timestamp = frame.timestamp;
  p.features = frontend.Extract(frame, &p.times);
  if (measure_row_offsets) {
    p.row_offsets =
        MeasureRowOffsets(frame.left, frame.right, p.features, sequence.camera().right_cx_offset);
  }
  return p;
}

// The rectification check (row offsets of stereo matches) runs on every n-th frame: by default
// every 5th, and on at most kRowOffsetFrames frames spread over a long run. Each costs about
// 1 ms of a prefetch worker (docs/measurements.md, "EuRoC-like rigs").
int RowOffsetEvery(const RunSettings& settings, int total) {
  constexpr int kRowOffsetFrames = 500;
  return settings.row_offset_every > 0 ? settings.row_offset_every
                                       : std::max(5, total / kRowOffsetFrames);
}

// Tracks a prepared frame and adds it to the result; `decode_ms` is the wait for it ("decode").
void TrackFrame(const PreparedFrame& prepared, double decode_ms, int row_offset_every,
                Odometry* odometry, RunResult* result) {
  result->times.Add("decode", decode_ms);
  result->times.Merge(prepared.times);
  result->stereo.AddFrame(prepared.features);
  Stopwatch step;
  odometry->ProcessFeatures(prepared.features, &result->times);
  result->times.Add("frame", step.ElapsedMs() + decode_ms);
  result->trajectory.timestamps.push_back(prepared.timestamp);
  if ((result->frames % row_offset_every) == 0) ++result->row_offset_frames;
  result->row_offsets.insert(result->row_offsets.end(), prepared.row_offsets.begin(),
                             prepared.row_offsets.end());
  ++result->frames;
}

// Ends the run: says what a long final refinement is waiting for, finishes the odometry and
// fills the result's poses (of the raw left camera or the body), exact times and totals.
void FinishRun(const StereoSequence& sequence, const RunSettings& settings, int total,
               const Stopwatch& wall, Odometry* odometry, RunResult* result) {
  const OdometryOptions& options = odometry->options();
  // A refinement of this many keyframes takes seconds or more.
  constexpr int kAnnouncedRefinement = 100;
  const int unrefined = odometry->num_keyframes() - odometry->backend_stats().refine.keyframes;
  if (settings.progress && options.refine && options.mode == OdometryMode::kBa &&
      unrefined >= kAnnouncedRefinement) {
    const std::string prefix = settings.label.empty() ? "" : settings.label + " ";
    std::fprintf(stderr, "%srefining the last %d keyframes\n", prefix.c_str(), unrefined);
  }
  Stopwatch finish;
  odometry->Finish();
  if (odometry->num_frames() > 0) result->times.Add("finish", finish.ElapsedMs());
  result->trajectory.poses = odometry->Poses();
  // Exact times (EuRoC's nanoseconds) of the frames processed, for the TUM output.
  const std::vector<int64_t>& ns = sequence.timestamps_ns();
  if (!ns.empty()) {
    result->trajectory.timestamps_ns.assign(ns.begin() + settings.first,
                                            ns.begin() + settings.first + result->frames);
  }
  // The odometry tracks the rectified left camera; the files hold the raw one's (or the body's).
  result->loops = odometry->loops();
  if (sequence.rectified_on_load() || settings.body_frame) {
    for (Pose& p : result->trajectory.poses) p = sequence.OutputPose(p, settings.body_frame);
    for (LoopClosure& l : result->loops)
      l.T_a_b = sequence.OutputPose(l.T_a_b, settings.body_frame);
  }
  result->seconds = wall.ElapsedMs() / 1000.0;
  result->keyframes = odometry->num_keyframes();
  result->lost_frames = odometry->lost_frames();
  result->backend = odometry->backend_stats();
  if (g_stop_signal != 0 && result->interrupted_by == 0 && result->frames < total) {
    result->interrupted_by = g_stop_signal;
  }
}

}  // namespace

RunResult RunOdometry(const StereoSequence& sequence, const OdometryOptions& options,
                      const RunSettings& settings) {
  const int last = settings.last < 0 ? static_cast<int>(sequence.size()) - 1 : settings.last;
  const int total = last - settings.first + 1;
  Odometry odometry(sequence.camera(), options);
  RunResult result;
  result.stereo = StereoStatistics(options.frontend.stereo.max_disparity_px);
  const bool tty = ::isatty(STDERR_FILENO);
  const int row_offset_every = RowOffsetEvery(settings, total);
  Stopwatch wall;
  // With two threads allowed, the next pairs are decoded and extracted while the current frame
  // is tracked and the window solved; "decode" then measures the wait for the next pair.
  const Frontend& frontend = odometry.frontend();
  OrderedPrefetcher<PreparedFrame> frames(
      settings.first, last, options.frontend.threads > 1 ? kFramesAhead : 0, kPrefetchWorkers,
      [&](int index) {
        return PrepareFrame(sequence, frontend, index,
                            (index - settings.first) % row_offset_every == 0);
      },
      "extract-frames");
  while (!frames.Done()) {
    if (g_stop_signal != 0) {
      result.interrupted_by = g_stop_signal;
      break;
    }
    Stopwatch decode;
    PreparedFrame prepared;
    try {
      prepared = frames.Next();
    } catch (const InputError& e) {
      result.failure = e.what();
      break;
    }
    TrackFrame(prepared, decode.ElapsedMs(), row_offset_every, &odometry, &result);
    if (settings.progress && (tty || result.frames % 100 == 0)) {
      const double fps = result.frames / std::max(1e-9, wall.ElapsedMs() / 1000.0);
      std::fputs(ProgressLine(settings.label, result.frames, total, fps, odometry, tty).c_str(),
                 stderr);
    }
  }
  if (settings.progress && tty) std::fprintf(stderr, "\n");
  FinishRun(sequence, settings, total, wall, &odometry, &result);
  return result;
}

nlohmann::ordered_json StageTimesToJson(const StageTimes& times) {
  nlohmann::ordered_json stages = nlohmann::ordered_json::object();
  for (const char* stage : {"decode", "rectify", "detect", "stereo", "associate", "pose", "backend",
                            "backend_wait", "frame", "finish"}) {
    if (!times.samples().count(stage)) continue;
    stages[stage] = {{"median_ms", times.Percentile(stage, 50)},
                     {"p95_ms", times.Percentile(stage, 95)},
                     {"samples", times.samples().at(stage).size()}};
  }
  return stages;
}

nlohmann::ordered_json CameraToJson(const StereoSequence& sequence, const char* focal_key) {
  const StereoCamera& c = sequence.camera();
  return {{"rectified_on_load", sequence.rectified_on_load()},
          {focal_key, c.fx},
          {"fy_px", c.fy},
          {"cx_px", c.cx},
          {"right_cx_offset_px", c.right_cx_offset},
          {"cy_px", c.cy},
          {"baseline_m", c.baseline},
          {"width", c.width},
          {"height", c.height}};
}

nlohmann::ordered_json RectificationToJson(const StereoSequence& sequence, const RunResult& run) {
  const StereoCamera& c = sequence.camera();
  nlohmann::ordered_json out = CameraToJson(sequence, "focal_px");
  if (sequence.rectified_on_load()) {
    out["raw_to_rectified_deg"] =
        RotationAngle(sequence.T_cam0_rect().linear()) * 180.0 / 3.14159265358979323846;
  }
  const RowOffsetStats rows =
      SummarizeRowOffsets(run.row_offsets, run.row_offset_frames, c.cx, c.cy);
  out["row_offset"] = {{"frames", rows.frames},
                       {"samples", rows.samples},
                       {"median_px", rows.median_px},
                       {"median_abs_px", rows.median_abs_px},
                       {"mad_px", rows.mad_px},
                       {"slope_u_per_100px", rows.slope_u_per_100px},
                       {"slope_v_per_100px", rows.slope_v_per_100px}};
  return out;
}

nlohmann::ordered_json StereoToJson(const StereoStatistics& stereo) {
  nlohmann::ordered_json disparity = nlohmann::ordered_json::object();
  for (const int p : {10, 25, 50, 75, 90}) {
    disparity["p" + std::to_string(p)] = stereo.DisparityPercentile(p);
  }
  return {{"frames", stereo.frames()},
          {"features_median", stereo.MedianFeatures()},
          {"matches_median", stereo.MedianMatches()},
          {"matches", stereo.matches()},
          {"disparity_bin_px", StereoStatistics::kBinPx},
          {"disparity_px", disparity}};
}

namespace {

nlohmann::ordered_json RefinementStatsToJson(const BlockRefinementStats& r) {
  return {{"keyframes", r.keyframes},
          {"blocks", r.blocks},
          {"failed_blocks", r.failed_blocks},
          {"landmarks", r.landmarks},
          {"initial_cost", r.initial_cost},
          {"final_cost", r.final_cost},
          {"iterations", r.iterations},
          {"unconverged_blocks", r.unconverged_blocks},
          {"seconds", r.seconds}};
}

// `refine`: the refinement again after the pose graph (loops.refine).
nlohmann::ordered_json LoopStatsToJson(const LoopClosureStats& stats,
                                       const BlockRefinementStats& refine) {
  nlohmann::ordered_json outcomes;
  for (const auto& [outcome, name] : EnumNames(LoopRejection{})) {
    outcomes[name] = stats.outcomes[static_cast<size_t>(outcome)];
  }
  nlohmann::ordered_json j = {
      {"keyframes", stats.keyframes},     {"candidates", stats.candidates},
      {"accepted", stats.accepted()},     {"outcomes", outcomes},
      {"search_seconds", stats.search_s}, {"verification_seconds", stats.verification_s},
      {"corrected", stats.corrected}};
  if (stats.accepted() > 0) {
    j["pose_graph"] = {{"usable", stats.graph.usable},
                       {"iterations", stats.graph.iterations},
                       {"initial_cost", stats.graph.initial_cost},
                       {"final_cost", stats.graph.final_cost},
                       {"seconds", stats.graph.seconds}};
    const LoopMisclosureStats& m = stats.misclosure;
    j["misclosure"] = {{"median_m", m.median_m},
                       {"max_m", m.max_m},
                       {"max_deg", m.max_deg},
                       {"median_percent_of_path", m.median_percent},
                       {"max_percent_of_path", m.max_percent},
                       {"drift_bound_percent", m.drift_bound_percent}};
  }
  if (refine.blocks > 0) {
    j["refinement"] = RefinementStatsToJson(refine);
    j["refinement"]["shared_landmarks"] = refine.shared_landmarks;
  }
  return j;
}

}  // namespace

nlohmann::ordered_json OffsetProfileToJson(const std::vector<OffsetBand>& profile) {
  nlohmann::ordered_json bands = nlohmann::ordered_json::array();
  for (const OffsetBand& b : profile) {
    const auto value = [&](double v) {
      return b.estimated ? nlohmann::ordered_json(v) : nlohmann::ordered_json();
    };
    bands.push_back({{"begin_px", b.begin_px},
                     {"end_px", b.end_px},
                     {"px", value(b.px)},
                     {"sigma_px", value(b.sigma_px)},
                     {"windows", b.windows}});
  }
  return bands;
}

nlohmann::ordered_json BackendStatsToJson(const BackendStats& stats) {
  nlohmann::ordered_json b = {{"window_solves", stats.window_solves},
                              {"failed_solves", stats.failed_solves},
                              {"outliers_removed", stats.outliers_removed}};
  if (stats.disparity_offset.estimated) {
    const DisparityOffsetEstimate& d = stats.disparity_offset;
    b["disparity_offset_px"] = d.px;
    b["disparity_offset_sigma_px"] = d.sigma_px;
    b["disparity_offset_windows"] = d.windows_used;
    b["disparity_offset_frames"] = d.frames_used;
    if (d.time_estimated) {
      b["time_offset_ms"] = d.time_offset_ms;
      b["time_offset_sigma_ms"] = d.time_sigma_ms;
    }
    if (d.field_estimated) {
      b["disparity_field_rows_px"] = d.field_rows_px;
      b["disparity_field_rows_sigma_px"] = d.field_rows_sigma_px;
      b["disparity_field_columns_px"] = d.field_columns_px;
      b["disparity_field_columns_sigma_px"] = d.field_columns_sigma_px;
    }
    if (!d.row_profile.empty())
      b["disparity_offset_row_profile"] = OffsetProfileToJson(d.row_profile);
    if (!d.column_profile.empty()) {
      b["disparity_offset_column_profile"] = OffsetProfileToJson(d.column_profile);
    }
  }
  if (stats.refined) {
    b["refine"] = RefinementStatsToJson(stats.refine);
  }
  if (stats.loops.ran) b["loops"] = LoopStatsToJson(stats.loops, stats.loops_refine);
  return b;
}

std::vector<LoopFileEntry> LoopFileEntries(const std::vector<LoopClosure>& loops) {
  std::vector<LoopFileEntry> entries;
  for (const LoopClosure& l : loops) {
    entries.push_back(
        {l.keyframe_a, l.keyframe_b, l.frame_a, l.frame_b, l.inliers, l.inlier_ratio, l.T_a_b});
  }
  return entries;
}

}  // namespace stereovo
