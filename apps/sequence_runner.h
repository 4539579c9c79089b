#pragma once

#include <csignal>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "backend/odometry.h"
#include "core/io/loop_file.h"
#include "core/io/stereo_sequence.h"
#include "core/io/trajectory_io.h"
#include "core/util/stage_timer.h"
#include "frontend/diagnostics/row_offset.h"
#include "frontend/diagnostics/stereo_statistics.h"

namespace stereovo {

struct RunSettings {
  int first = 0;
  int last = -1;  // inclusive; -1: the last frame
  bool progress = true;
  std::string label;  // shown in progress lines
  // Poses of the body frame (StereoSequence::T_body_cam0) instead of the left camera's.
  bool body_frame = false;
  // The rectification check (row offsets of stereo matches) on every n-th frame from `first`;
  // 0: the run's default, every 5th frame and at most 500 frames spread over a long run.
  int row_offset_every = 0;
};

struct RunResult {
  Trajectory trajectory;  // one pose per processed frame
  StageTimes times;
  double seconds = 0.0;
  int frames = 0;
  int keyframes = 0;
  int lost_frames = 0;
  BackendStats backend;
  // Accepted by the loop closer (loops.enable); T_a_b in the frame of the trajectory's poses.
  std::vector<LoopClosure> loops;
  int interrupted_by = 0;  // signal number, 0 when the run completed
  std::string failure;     // InputError met while reading a frame (empty: none)
  // Vertical offsets of stereo matches (the rectification check), from row_offset_frames frames.
  std::vector<RowOffset> row_offsets;
  int row_offset_frames = 0;
  // Features, stereo matches and their disparities, of every frame processed.
  StereoStatistics stereo;
  double fps() const { return frames / std::max(1e-9, seconds); }
};

// Opens the sequence a command names: `dir` in the layout called `layout_name` (auto, kitti,
// euroc or rig; core/io/sequence_layout.h), `rig_path` a Kalibr camchain (empty:
// DIR/camchain.yaml). Warns on stderr, unless `quiet`, when there is no times file. Throws
// InputError.
StereoSequence OpenSequenceArgument(const std::string& dir, const std::string& layout_name,
                                    const std::string& rig_path, bool quiet);

// Sets the range [first, last] (last: default the sequence's last frame) of `settings`, checked
// against the sequence; throws InputError naming --first or --last.
void SetFrameRange(const StereoSequence& sequence, int first, std::optional<int> last,
                   RunSettings* settings);

// --frame: true for "body" (poses of the body frame), false for "camera"; throws InputError when
// the sequence (folder `dir`) has no body frame.
bool BodyFrameArgument(const std::string& frame, const StereoSequence& sequence,
                       const std::string& dir);

// Runs the odometry over frames [first, last] of the sequence, one at a time. Stops early on
// SIGINT/SIGTERM (see InstallStopSignals) or when a frame cannot be read; what was processed up
// to then is in the result.
RunResult RunOdometry(const StereoSequence& sequence, const OdometryOptions& options,
                      const RunSettings& settings);

// The progress line of a run after `frames` of `total` frames at `fps` frames per second: on a
// terminal (`tty`) one that rewrites itself ("\r..."), otherwise a line of its own. When the batch
// refinement runs (mode ba with refine) it also says how many keyframes it has refined so far.
std::string ProgressLine(const std::string& label, int frames, int total, double fps,
                         const Odometry& odometry, bool tty);

// Makes SIGINT and SIGTERM request a clean stop of RunOdometry instead of killing the process.
void InstallStopSignals();

// Median and 95th percentile time per stage, and the frame totals, as JSON.
nlohmann::ordered_json StageTimesToJson(const StageTimes& times);

// The camera the odometry ran with: rectified focal length, principal point and baseline, and
// for a raw rig rectified on load the rotation between the raw and rectified left camera.
// Also the row offsets of the stereo matches (frontend/diagnostics/row_offset.h) the run measured.
nlohmann::ordered_json RectificationToJson(const StereoSequence& sequence, const RunResult& run);
// The camera the odometry ran with (for a raw rig the rectified one made on load), as JSON:
// rectified_on_load, then `focal_key` (fx), fy_px, cx_px, right_cx_offset_px, cy_px,
// baseline_m, width, height.
nlohmann::ordered_json CameraToJson(const StereoSequence& sequence, const char* focal_key);

// The per-frame medians of the left features and of the stereo matches, and the percentiles of
// the matches' disparities over the run, as JSON.
nlohmann::ordered_json StereoToJson(const StereoStatistics& stereo);

// Window solve counts and the offline refinement's cost before/after and time, as JSON.
nlohmann::ordered_json BackendStatsToJson(const BackendStats& stats);

// The disparity offset's profile over the image (DisparityOffsetEstimate::row_profile or
// column_profile) as a JSON array of bands: begin_px, end_px, px and sigma_px (null when the band
// was never read), windows.
nlohmann::ordered_json OffsetProfileToJson(const std::vector<OffsetBand>& profile);

// The accepted loops as the loops file holds them (core/io/loop_file.h).
std::vector<LoopFileEntry> LoopFileEntries(const std::vector<LoopClosure>& loops);

}  // namespace stereovo
