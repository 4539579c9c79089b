// stereovo calib-check: runs the odometry (ba) with the disparity offset estimated and the row
// offsets measured on every frame, and says which number of the stated calibration looks off.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>
#include <vector>

#include "apps/calib_check_verdict.h"
#include "apps/commands.h"
#include "apps/sequence_runner.h"
#include "backend/odometry_config.h"
#include "core/eval/evaluation_json.h"
#include "core/io/atomic_file.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

// Row offsets on every frame, not the run's every 5th: they are half of what the check reports,
// and cost about 1 ms of a prefetch worker each.
constexpr int kRowOffsetEvery = 1;
// The offset's profile over the image, unless the configuration asks for other bands: 8 bands of
// 47 rows and of 155 columns on KITTI's images; a band solve per window and axis.
constexpr int kProfileBands = 8;
// The field's per-window prior sigma, at least (px): run's 0.2 lets a 51-frame clip's windows
// reach only 80-86 % of the field that 1.0 reads (01: 0.95 / 0.61 px against 1.10 / 0.76).
constexpr double kFieldPriorSigmaPx = 1.0;

// The largest distance of a pose from the first, in metres.
double LargestDisplacementM(const std::vector<Pose>& poses) {
  double largest = 0.0;
  for (const Pose& p : poses) {
    largest = std::max(largest, (p.translation() - poses.front().translation()).norm());
  }
  return largest;
}

CalibrationSource SourceOf(const StereoSequence& seq) {
  if (seq.layout() == "kitti_raw" || seq.layout() == "kitti_raw_color") {
    return seq.rectified_on_load() ? CalibrationSource::kKittiRawUnrectified
                                   : CalibrationSource::kKittiRawRectified;
  }
  CalibrationSource source = CalibrationSource::kKittiCalib;
  FromName(seq.layout(), &source);  // the other layouts and their sources share their names
  return source;
}

// A number, or null when `valid` is false.
nlohmann::ordered_json NumberOrNull(bool valid, double value) {
  return valid ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
}

nlohmann::ordered_json CalibCheckJson(const CalibCheckArgs& args, const StereoSequence& seq,
                                      const RunSettings& settings, const RunResult& run,
                                      const CalibCheckMeasurements& m, const CalibCheckVerdict& v,
                                      const CalibCheckOptions& thresholds) {
  const DisparityOffsetEstimate& d = m.disparity_offset;
  const RowOffsetStats& rows = m.row_offset;
  const bool has_rows = rows.samples > 0;
  nlohmann::ordered_json j;
  j["sequence"] = args.sequence_dir;
  j["layout"] = seq.layout();
  j["disparity_offset_px"] = NumberOrNull(d.estimated, d.px);
  j["disparity_offset_sigma_px"] = NumberOrNull(d.estimated, d.sigma_px);
  j["disparity_offset_estimated"] = d.estimated;
  j["disparity_offset_observable"] = v.disparity_offset_observable;
  j["disparity_offset_windows"] = d.windows_used;
  j["disparity_offset_keyframes"] = d.frames_used;
  const DisparityOffsetEstimate& up = m.upper_half;
  const DisparityOffsetEstimate& low = m.lower_half;
  j["disparity_offset_upper_half_px"] = NumberOrNull(up.estimated, up.px);
  j["disparity_offset_upper_half_sigma_px"] = NumberOrNull(up.estimated, up.sigma_px);
  j["disparity_offset_lower_half_px"] = NumberOrNull(low.estimated, low.px);
  j["disparity_offset_lower_half_sigma_px"] = NumberOrNull(low.estimated, low.sigma_px);
  j["disparity_offset_row_profile"] = OffsetProfileToJson(d.row_profile);
  j["disparity_offset_column_profile"] = OffsetProfileToJson(d.column_profile);
  j["disparity_offset_systematic_px"] = NumberOrNull(d.estimated, SystematicOffsetPx(m));
  j["disparity_offset_total_sigma_px"] = NumberOrNull(d.estimated, TotalOffsetSigmaPx(m));
  j["time_offset_ms"] = NumberOrNull(d.time_estimated, d.time_offset_ms);
  j["time_offset_sigma_ms"] = NumberOrNull(d.time_estimated, d.time_sigma_ms);
  j["disparity_field_rows_px"] = NumberOrNull(d.field_estimated, d.field_rows_px);
  j["disparity_field_rows_sigma_px"] = NumberOrNull(d.field_estimated, d.field_rows_sigma_px);
  j["disparity_field_columns_px"] = NumberOrNull(d.field_estimated, d.field_columns_px);
  j["disparity_field_columns_sigma_px"] = NumberOrNull(d.field_estimated, d.field_columns_sigma_px);
  j["row_offset_median_px"] = NumberOrNull(has_rows, rows.median_px);
  j["row_offset_mad_px"] = NumberOrNull(has_rows, rows.mad_px);
  j["row_offset_median_abs_px"] = NumberOrNull(has_rows, rows.median_abs_px);
  j["row_offset_slope_u_per_100px"] = NumberOrNull(has_rows, rows.slope_u_per_100px);
  j["row_offset_slope_v_per_100px"] = NumberOrNull(has_rows, rows.slope_v_per_100px);
  j["row_offset_samples"] = rows.samples;
  j["row_offset_frames"] = rows.frames;
  j["frames_used"] = run.frames;
  j["first_frame"] = settings.first;
  j["last_frame"] = settings.first + run.frames - 1;
  j["displacement_baselines"] = m.displacement_baselines;
  j["disparity_offset_check"] = ToName(v.disparity_offset);
  j["row_offset_check"] = ToName(v.row_offset);
  j["time_offset_check"] = ToName(v.time_offset);
  j["disparity_field_check"] = ToName(v.disparity_field);
  j["findings"] = v.findings;
  j["verdict"] = v.line;
  // The calibration the odometry ran with: for a raw rig the rectified camera made on load.
  j["calibration"] = CameraToJson(seq, "fx_px");
  j["thresholds"] = {{"min_disparity_offset_px", thresholds.min_disparity_offset_px},
                     {"significance_sigmas", thresholds.significance_sigmas},
                     {"max_disparity_sigma_px", thresholds.max_disparity_sigma_px},
                     {"min_row_offset_px", thresholds.min_row_offset_px},
                     {"min_row_slope_per_100px", thresholds.min_row_slope_per_100px},
                     {"min_row_samples", thresholds.min_row_samples},
                     {"min_time_offset_ms", thresholds.min_time_offset_ms},
                     {"min_field_px", thresholds.min_field_px}};
  j["config"] = args.config_path.empty() ? nlohmann::ordered_json()
                                         : nlohmann::ordered_json(args.config_path);
  j["output"] = args.output ? nlohmann::ordered_json(*args.output) : nlohmann::ordered_json();
  return j;
}

// The configuration --write-config writes: `given` (--config's options) with the offset and the
// field set to what the check found off, 0 where it found them consistent (a sub-threshold
// offset written into the file made pnp worse: 06 0.042 -> 0.068 m ATE), as given where it could
// not tell; and a comment saying what was measured.
std::string WrittenConfig(const CalibCheckArgs& args, const RunSettings& settings,
                          const RunResult& run, OdometryOptions given,
                          const CalibCheckMeasurements& m, const CalibCheckVerdict& v) {
  const DisparityOffsetEstimate& d = m.disparity_offset;
  DisparityOffsetOptions& offset = given.disparity_offset;
  if (v.disparity_offset != CheckOutcome::kUndetermined && d.estimated) {
    offset.offset_px = v.disparity_offset == CheckOutcome::kOff ? d.px : 0.0;
  }
  if (v.disparity_field != CheckOutcome::kUndetermined && d.field_estimated) {
    const bool off = v.disparity_field == CheckOutcome::kOff;
    offset.field_rows_px = off ? d.field_rows_px : 0.0;
    offset.field_columns_px = off ? d.field_columns_px : 0.0;
  }
  ValidateOdometryOptions(given);  // a measurement beyond the keys' ranges: exit 2, no file
  char text[512];
  std::string comment = "Written by stereovo calib-check on " + args.sequence_dir + ", frames " +
                        std::to_string(settings.first) + "-" +
                        std::to_string(settings.first + run.frames - 1) + ", with " +
                        (args.config_path.empty() ? std::string("the default configuration")
                                                  : "--config " + args.config_path) +
                        ".\n";
  comment +=
      "For stereovo run --config on this rig with its calibration files as they are: the\n"
      "options calib-check was given, and the corrections it found (0 where it found the\n"
      "quantity consistent, as given where it could not tell).\n";
  if (d.estimated) {
    std::snprintf(text, sizeof(text),
                  "backend.disparity_offset_px: measured %+.3f +- %.3f px, %s\n", d.px, d.sigma_px,
                  ToName(v.disparity_offset));
    comment += text;
  }
  if (d.field_estimated) {
    std::snprintf(text, sizeof(text),
                  "backend.disparity_field_rows_px, _columns_px: measured %+.3f +- %.3f, "
                  "%+.3f +- %.3f px, %s\n",
                  d.field_rows_px, d.field_rows_sigma_px, d.field_columns_px,
                  d.field_columns_sigma_px, ToName(v.disparity_field));
    comment += text;
  }
  if (v.time_offset == CheckOutcome::kOff) {
    comment +=
        "The exposure time offset is not written: backend.estimate_time_offset estimates it.\n";
  }
  comment += "verdict: " + v.line + "\n";
  return OdometryConfigYaml(given, comment);
}

// The disparity offset a run estimates from the features of the image rows [row_begin, row_end)
// alone (row_end 0: to the last row); not estimated when the run fails.
DisparityOffsetEstimate HalfImageOffset(const StereoSequence& seq, OdometryOptions options,
                                        RunSettings settings, int row_begin, int row_end,
                                        bool quiet) {
  options.frontend.features.row_begin = row_begin;
  options.frontend.features.row_end = row_end;
  options.disparity_offset.profile_rows = 0;
  options.disparity_offset.profile_columns = 0;
  settings.row_offset_every = std::numeric_limits<int>::max();  // the first frame's only
  settings.label = row_begin == 0 ? "upper half" : "lower half";
  settings.progress = !quiet;
  const RunResult run = RunOdometry(seq, options, settings);
  if (!run.failure.empty() || run.interrupted_by != 0) return {};
  return run.backend.disparity_offset;
}

// "  rows 0-47 +0.47 (0.05), 47-94 ...: spread 0.67 px", where `what` is "rows" or "columns";
// nothing when not measured.
void PrintProfile(const char* heading, const char* what, const std::vector<OffsetBand>& profile) {
  if (profile.empty()) return;
  std::string line;
  double lowest = std::numeric_limits<double>::infinity(), highest = -lowest;
  for (const OffsetBand& b : profile) {
    char text[96];
    if (b.estimated) {
      std::snprintf(text, sizeof(text), "%d-%d %+.2f (%.2f)", b.begin_px, b.end_px, b.px,
                    b.sigma_px);
      lowest = std::min(lowest, b.px);
      highest = std::max(highest, b.px);
    } else {
      std::snprintf(text, sizeof(text), "%d-%d -", b.begin_px, b.end_px);
    }
    line += (line.empty() ? "" : ", ") + std::string(text);
  }
  std::printf("  %s, %s %s px", heading, what, line.c_str());
  if (highest >= lowest) std::printf(": spread %.2f px", highest - lowest);
  std::printf("\n");
}

void PrintReport(const CalibCheckArgs& args, const StereoSequence& seq, const RunSettings& settings,
                 const RunResult& run, const CalibCheckMeasurements& m,
                 const CalibCheckVerdict& v) {
  const StereoCamera& c = seq.camera();
  std::printf(
      "calib-check %s: %s layout, frames %d-%d (%d), the camera moved up to %.3g stereo "
      "baselines from its start\n",
      args.sequence_dir.c_str(), seq.layout().c_str(), settings.first,
      settings.first + run.frames - 1, run.frames, m.displacement_baselines);
  std::printf("%s: fx %.3f px, cx %.3f px, cy %.3f px, baseline %.4f m\n",
              seq.rectified_on_load() ? "rectified on load" : "stated calibration", c.fx, c.cx,
              c.cy, c.baseline);
  const DisparityOffsetEstimate& d = m.disparity_offset;
  if (d.estimated) {
    std::printf("disparity offset: %+.3f +- %.3f px (%d window solves, %d keyframes)\n", d.px,
                d.sigma_px, d.windows_used, d.frames_used);
  } else {
    std::printf("disparity offset: not estimated\n");
  }
  if (m.upper_half.estimated && m.lower_half.estimated) {
    std::printf(
        "  by half image: upper %+.3f +- %.3f px, lower %+.3f +- %.3f px: +- %.3f px "
        "systematic, +- %.3f px in all\n",
        m.upper_half.px, m.upper_half.sigma_px, m.lower_half.px, m.lower_half.sigma_px,
        SystematicOffsetPx(m), TotalOffsetSigmaPx(m));
  }
  PrintProfile("down the image (each band its own offset, the poses shared)", "rows",
               d.row_profile);
  PrintProfile("across the image", "columns", d.column_profile);
  if (d.time_estimated) {
    std::printf(
        "right exposure time offset: %+.3f +- %.3f ms (positive: the right image is taken after "
        "the left; backend.estimate_time_offset)\n",
        d.time_offset_ms, d.time_sigma_ms);
  }
  if (d.field_estimated) {
    std::printf(
        "disparity field: %+.3f +- %.3f px y^2, %+.3f +- %.3f px -x^2 (u_right + offset + rows "
        "y^2 - columns x^2, x and y over the half image; backend.estimate_disparity_field)\n",
        d.field_rows_px, d.field_rows_sigma_px, d.field_columns_px, d.field_columns_sigma_px);
  }
  const RowOffsetStats& r = m.row_offset;
  std::printf(
      "row offset (v_right - v_left): median %+.3f px, MAD %.3f px, %d matches on %d "
      "frames; change %+.3f px per 100 px across, %+.3f down\n",
      r.median_px, r.mad_px, r.samples, r.frames, r.slope_u_per_100px, r.slope_v_per_100px);
  std::printf("verdict: %s\n", v.line.c_str());
}

}  // namespace

int CalibCheckCommand(const CalibCheckArgs& args) {
  const CalibCheckOptions thresholds;
  thresholds.Validate();
  const OdometryOptions given = LoadOdometryOptions(args.config_path);
  OdometryOptions options = given;
  // The offset is estimated in the window solves of ba, whatever the configuration's mode.
  options.mode = OdometryMode::kBa;
  options.disparity_offset.estimate = true;
  DisparityOffsetOptions& offset = options.disparity_offset;
  // And the disparity field with it: real rectifications carry a saddle of up to 1.4 px that a
  // single offset averages by where the features lie (docs/calibration.md, "The disparity field").
  // Under a prior of at least kFieldPriorSigmaPx, so that a short clip's windows reach it.
  offset.estimate_field = true;
  offset.field_prior_sigma_px = std::max(offset.field_prior_sigma_px, kFieldPriorSigmaPx);
  if (offset.profile_rows == 0 && offset.profile_columns == 0) {
    offset.profile_rows = kProfileBands;
    offset.profile_columns = kProfileBands;
  }
  ValidateOdometryOptions(options);
  const TrajectoryFormat format = ParseTrajectoryFormat(args.format);

  const StereoSequence seq =
      OpenSequenceArgument(args.sequence_dir, args.layout, args.rig_path, args.quiet);
  RunSettings settings;
  SetFrameRange(seq, args.first, args.last, &settings);
  settings.progress = !args.quiet;
  settings.row_offset_every = kRowOffsetEvery;
  if (args.json_path) CheckWritable(*args.json_path);
  if (args.output) CheckWritable(*args.output);
  if (args.write_config) CheckWritable(*args.write_config);

  InstallStopSignals();
  const RunResult run = RunOdometry(seq, options, settings);
  if (args.output) WriteTrajectory(*args.output, run.trajectory, format);
  if (!run.failure.empty()) {
    throw InputError(run.failure + (args.output
                                        ? " (the " + std::to_string(run.frames) +
                                              " poses before it are in " + *args.output + ")"
                                        : std::string()));
  }
  if (run.interrupted_by != 0) {
    std::fprintf(stderr, "interrupted by signal %d after %d frames: no calibration check\n",
                 run.interrupted_by, run.frames);
    return 128 + run.interrupted_by;
  }

  const StereoCamera& camera = seq.camera();
  CalibCheckMeasurements m;
  m.disparity_offset = run.backend.disparity_offset;
  if (m.disparity_offset.estimated) {
    const int split_row = static_cast<int>(std::lround(camera.cy));
    m.upper_half = HalfImageOffset(seq, options, settings, 0, split_row, args.quiet);
    m.lower_half = HalfImageOffset(seq, options, settings, split_row, 0, args.quiet);
  }
  m.row_offset = SummarizeRowOffsets(run.row_offsets, run.row_offset_frames, camera.cx, camera.cy);
  m.focal_px = camera.fx;
  m.displacement_baselines = LargestDisplacementM(run.trajectory.poses) / camera.baseline;
  m.min_travel_baselines = options.disparity_offset.min_travel_baselines;
  m.source = SourceOf(seq);
  if (seq.layout() == "kitti_raw_color") m.right_camera = "03";
  if (m.source == CalibrationSource::kKittiCalib ||
      m.source == CalibrationSource::kKittiRawRectified) {
    m.stated_right_cx_px = camera.cx + camera.right_cx_offset;
  }
  const CalibCheckVerdict verdict = JudgeCalibration(m, thresholds);

  if (args.json_path) {
    WriteFileAtomically(*args.json_path, JsonReportText(CalibCheckJson(args, seq, settings, run, m,
                                                                       verdict, thresholds)));
  }
  if (args.write_config) {
    WriteFileAtomically(*args.write_config, WrittenConfig(args, settings, run, given, m, verdict));
  }
  PrintReport(args, seq, settings, run, m, verdict);
  return kExitOk;
}

}  // namespace stereovo
