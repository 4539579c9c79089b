#pragma once

#include <functional>
#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "synth/options.h"
#include "synth/world.h"

namespace stereovo {

struct SyntheticSequenceInfo {
  std::string sequence_dir;  // kitti: ROOT/sequences/NAME; euroc: ROOT/NAME (holding mav0/)
  // kitti: ROOT/poses/NAME.txt; euroc: ROOT/NAME/mav0/state_groundtruth_estimate0/data.csv
  std::string poses_path;
  int frames = 0;
  double render_seconds = 0.0;  // wall time of rendering and writing the images
};

// The camera path of a sequence, T_world_camera of the left camera (cam0): the built-in drive
// (kitti: the street drive, world = first camera; euroc: the courtyard flight, world = the
// courtyard's frame), or the first `frames` poses of options.trajectory_path re-expressed
// relative to its first pose. Throws InputError.
std::vector<Pose> SyntheticSequencePoses(const SyntheticSequenceOptions& options);

// The world the sequence is rendered in, for the path `poses` (SyntheticSequencePoses): the
// courtyard for the built-in euroc flight, else the street (or with --scene highway, the
// highway) along the path.
SyntheticWorld SyntheticSequenceWorld(const SyntheticSequenceOptions& options,
                                      const std::vector<Pose>& poses);

// Renders a whole sequence in the layout of options.format:
//  kitti: ROOT/sequences/NAME/{image_0,image_1}/000000.png ..., calib.txt (P0..P3), times.txt,
//         and the ground truth ROOT/poses/NAME.txt;
//  euroc: ROOT/NAME/mav0/... (WriteSyntheticEurocSequence).
// `progress(done, total)` is called after each frame when given. Throws InputError.
SyntheticSequenceInfo WriteSyntheticSequence(
    const std::string& root, const SyntheticSequenceOptions& options,
    const std::function<void(int, int)>& progress = nullptr);

// calib.txt and times.txt content in the KITTI number format.
std::string FormatKittiCalib(const StereoCamera& camera);
std::string FormatKittiTimes(int frames, double interval);

}  // namespace stereovo
