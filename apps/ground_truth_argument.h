#pragma once

#include <string>
#include <vector>

#include "core/eval/ground_truth_check.h"
#include "core/io/trajectory_io.h"

namespace stereovo {

// The ground truth a command is given (--gt), and the check every command makes of it.

// The ground truth of `run --gt` and `compare --gt`: what eval takes (ReadGroundTruth,
// core/eval/ground_truth_pairing.h), for a run over frames [first, last]. A file without times
// (KITTI poses) is paired by frame index, its pose first + k with the run's pose k; one with
// times (TUM, EuRoC, KITTI raw OXTS) by time, as eval pairs by default.
struct RunGroundTruth {
  std::string path;  // as given
  Trajectory trajectory;
  int first_frame = 0;
  bool by_time() const { return trajectory.has_timestamps(); }
};

// Reads the ground truth for frames [first, last]. Without times it must hold a pose for frame
// `last`, and the stretches of [first, last] that look interpolated are warned about on stderr.
// Throws InputError.
RunGroundTruth ReadRunGroundTruth(const std::string& path, int first, int last);

// A run's poses and the ground truth's, paired, each taken relative to its first pair.
struct PairedRun {
  std::vector<Pose> gt;
  std::vector<Pose> est;
};

// Pairs the run's trajectory (pose k is frame first_frame + k) with the ground truth; throws
// InputError with fewer than 2 pairs by time.
PairedRun PairRunWithGroundTruth(const RunGroundTruth& gt, const Trajectory& run);

// Warns on stderr about stretches of `gt` (pose 0 = frame first_frame) that look interpolated
// (FindConstantRateStretches); returns them in frame numbers.
std::vector<FrameRange> WarnAboutGroundTruth(const std::string& path, const std::vector<Pose>& gt,
                                             int first_frame);

}  // namespace stereovo
