#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// One accepted loop of a run: the newer keyframe b seen again from the older keyframe a.
struct LoopFileEntry {
  int keyframe_a = 0, keyframe_b = 0;  // keyframe ids, a < b (a: the older one)
  int frame_a = 0, frame_b = 0;        // 0-based input frame indices = line numbers (from 0)
                                       // of the run's output trajectory file
  int inliers = 0;                     // verified inlier count
  double inlier_ratio = 0.0;           // inliers / candidate matches, in (0, 1]
  Pose T_a_b;                          // b's camera in a's camera frame: p_a = T_a_b * p_b
};

// The loops file: the header "# stereovo loops v1" and a line naming the columns, then one line
// per loop, "kf_a kf_b frame_a frame_b inliers ratio tx ty tz qx qy qz qw", the numbers as %.17g
// (a double read back is the double written). The rotation is written as a unit quaternion with
// qw >= 0, so T_a_b's rotation matrix comes back to within a few 1e-16, not bit for bit. Throws
// std::invalid_argument for an entry ReadLoopFile would reject or a T_a_b that is not a finite
// rigid transform (a bug of the caller).
std::string FormatLoopFile(const std::vector<LoopFileEntry>& loops);

// Writes FormatLoopFile atomically (WriteFileAtomically); throws InputError naming `path` when
// the write fails.
void WriteLoopFile(const std::string& path, const std::vector<LoopFileEntry>& loops);

// Reads a loops file: its first line must be the header's "# stereovo loops v1"; after it, blank
// lines and '#' comments are skipped, and no loop lines is no loops. Throws InputError naming the
// file (and line) for a missing header, a line that is not 13 numbers, an id that is not an
// integer, a number that is not finite, a negative id, keyframe_a >= keyframe_b or
// frame_a >= frame_b, inliers < 1, a ratio outside (0, 1] or a quaternion whose norm is off 1 by
// more than 1e-6. The quaternion is normalized before it becomes T_a_b's rotation.
std::vector<LoopFileEntry> ReadLoopFile(const std::string& path);

}  // namespace stereovo
