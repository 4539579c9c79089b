#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// Poses of the left camera in the frame of the first (T_world_camera), one per frame.
struct Trajectory {
  std::vector<double> timestamps;  // seconds; may be empty for KITTI files
  std::vector<Pose> poses;
  size_t size() const { return poses.size(); }
};

enum class TrajectoryFormat { kKitti, kTum };

// Parses "kitti" or "tum"; throws InputError otherwise.
TrajectoryFormat ParseTrajectoryFormat(const std::string& name);

// KITTI: 12 numbers a line, row-major 3x4. The matrices are kept as they are in the file (not
// re-orthonormalized), as the devkit does. Throws InputError with file and line.
std::vector<Pose> ReadKittiPoses(const std::string& path);
// TUM: "t tx ty tz qx qy qz qw"; lines starting with '#' are comments.
Trajectory ReadTumTrajectory(const std::string& path);
// Detects the format from the first data line (12 numbers: KITTI, 8: TUM).
Trajectory ReadTrajectory(const std::string& path);

std::string FormatKittiPoses(const std::vector<Pose>& poses);
std::string FormatTumTrajectory(const Trajectory& trajectory);

// Atomic writes (temporary file + rename).
void WriteKittiPoses(const std::string& path, const std::vector<Pose>& poses);
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);
void WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                     TrajectoryFormat format);

}  // namespace stereovo
