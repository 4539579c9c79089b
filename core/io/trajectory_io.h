#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// Poses of the left camera in the frame of the first (T_world_camera), one per frame.
struct Trajectory {
  std::vector<double> timestamps;  // seconds; may be empty for KITTI files
  // The same times in integer nanoseconds when they are known exactly (EuRoC's data.csv, a TUM
  // file with plain decimal times); empty otherwise. A double holds a time of 1.4e9 s only to
  // about 0.2 us, so exact times are kept here for writing and association.
  std::vector<int64_t> timestamps_ns;
  std::vector<Pose> poses;
  size_t size() const { return poses.size(); }
  bool has_timestamps() const { return !poses.empty() && timestamps.size() == poses.size(); }
};

// The trajectory's times in nanoseconds: timestamps_ns when filled, otherwise the seconds
// rounded to the nearest nanosecond. Requires has_timestamps(); throws InputError for a time
// beyond +-9.2e9 s.
std::vector<int64_t> TimestampsInNs(const Trajectory& trajectory);

// "1403715273.262142976": seconds with exactly 9 decimals, the exact text of a nanosecond time.
std::string FormatNsAsSeconds(int64_t ns);

enum class TrajectoryFormat { kKitti, kTum };

// Parses "kitti" or "tum"; throws InputError otherwise.
TrajectoryFormat ParseTrajectoryFormat(const std::string& name);

// KITTI: 12 numbers a line, row-major 3x4. The matrices are kept as they are in the file (not
// re-orthonormalized), as the devkit does. Throws InputError with file and line.
std::vector<Pose> ReadKittiPoses(const std::string& path);
// TUM: "t tx ty tz qx qy qz qw"; lines starting with '#' are comments. Fills timestamps and,
// when every time is a plain decimal with at most 9 decimals, timestamps_ns exactly.
Trajectory ReadTumTrajectory(const std::string& path);
// Detects the format from the first data line: comma-separated (or a .csv file) is the EuRoC
// ground-truth CSV (ReadEurocGroundTruth), 8 numbers TUM, anything else KITTI.
Trajectory ReadTrajectory(const std::string& path);

// Reads a times file (KITTI times.txt: one time in seconds a line, blank lines skipped, not
// decreasing): the seconds, and in *exact_ns (when given) the same times in nanoseconds when
// every one is a plain decimal, else nothing. Throws InputError naming the file and line.
std::vector<double> ReadTimesFile(const std::string& path,
                                  std::vector<int64_t>* exact_ns = nullptr);
// ReadTimesFile into trajectory->timestamps and timestamps_ns; also throws InputError when the
// count differs from the trajectory's poses.
void ReadTimesInto(const std::string& path, Trajectory* trajectory);

std::string FormatKittiPoses(const std::vector<Pose>& poses);
// One line per pose. The time is timestamps_ns as FormatNsAsSeconds writes it when filled (so
// the text equals a EuRoC data.csv's nanoseconds exactly), else timestamps with 6 decimals,
// else 0.1 s steps. timestamps_ns, when not empty, must have one entry per pose
// (std::invalid_argument otherwise).
std::string FormatTumTrajectory(const Trajectory& trajectory);

// Atomic writes (temporary file + rename).
void WriteKittiPoses(const std::string& path, const std::vector<Pose>& poses);
void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory);
void WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                     TrajectoryFormat format);

}  // namespace stereovo
