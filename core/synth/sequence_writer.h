#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "core/synth/options.h"

namespace stereovo {

struct SyntheticSequenceInfo {
  std::string sequence_dir;  // ROOT/sequences/NAME
  std::string poses_path;    // ROOT/poses/NAME.txt
  int frames = 0;
  double render_seconds = 0.0;  // wall time of rendering and writing the images
};

// The camera path of a sequence: the built-in drive, or the first `frames` poses of
// options.trajectory_path re-expressed relative to its first pose. Throws InputError.
std::vector<Pose> SyntheticSequencePoses(const SyntheticSequenceOptions& options);

// Renders a whole sequence in the KITTI odometry layout: ROOT/sequences/NAME/{image_0,image_1}/
// 000000.png ..., calib.txt (P0..P3), times.txt, and the ground truth ROOT/poses/NAME.txt.
// `progress(done, total)` is called after each frame when given. Throws InputError.
SyntheticSequenceInfo WriteSyntheticSequence(
    const std::string& root, const SyntheticSequenceOptions& options,
    const std::function<void(int, int)>& progress = nullptr);

// calib.txt and times.txt content in the KITTI number format.
std::string FormatKittiCalib(const StereoCamera& camera);
std::string FormatKittiTimes(int frames, double interval);

}  // namespace stereovo
