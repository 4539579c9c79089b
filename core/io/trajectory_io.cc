#include "core/io/trajectory_io.h"

#include <cmath>
#include <cstdio>
#include <string>

#include "core/io/atomic_file.h"
#include "core/io/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

TrajectoryFormat ParseTrajectoryFormat(const std::string& name) {
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "tum") return TrajectoryFormat::kTum;
  throw InputError("--format must be 'kitti' or 'tum', got '" + name + "'");
}

namespace {

bool IsComment(const std::string& line) {
  const size_t p = line.find_first_not_of(" \t");
  return p != std::string::npos && line[p] == '#';
}

// Reads lines of exactly `count` finite numbers, skipping blank and comment lines.
std::vector<std::vector<double>> ReadNumberRows(const std::string& path, size_t count,
                                                const char* format_name) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<std::vector<double>> rows;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (IsBlank(lines[i]) || IsComment(lines[i])) continue;
    const std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    std::vector<double> values;
    std::string bad;
    if (!ParseNumbers(tokens, &values, &bad)) {
      ThrowInputError(path, line_no, "not a finite number: '" + bad + "'");
    }
    if (values.size() != count) {
      ThrowInputError(path, line_no,
                      std::string(format_name) + " pose line must have " + std::to_string(count) +
                          " numbers, found " + std::to_string(values.size()));
    }
    rows.push_back(std::move(values));
  }
  if (rows.empty()) ThrowInputError(path, 0, "no poses in file (empty)");
  return rows;
}

}  // namespace

std::vector<Pose> ReadKittiPoses(const std::string& path) {
  const auto rows = ReadNumberRows(path, 12, "KITTI");
  std::vector<Pose> poses;
  poses.reserve(rows.size());
  for (const auto& r : rows) poses.push_back(PoseFromRowMajor3x4(r.data()));
  return poses;
}

Trajectory ReadTumTrajectory(const std::string& path) {
  const auto rows = ReadNumberRows(path, 8, "TUM");
  Trajectory traj;
  for (size_t i = 0; i < rows.size(); ++i) {
    const auto& r = rows[i];
    Eigen::Quaterniond q(r[7], r[4], r[5], r[6]);
    if (q.norm() < 1e-9) ThrowInputError(path, 0, "zero quaternion in pose " + std::to_string(i));
    Pose T = Pose::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(r[1], r[2], r[3]);
    traj.timestamps.push_back(r[0]);
    traj.poses.push_back(T);
  }
  return traj;
}

Trajectory ReadTrajectory(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  for (const std::string& line : lines) {
    if (IsBlank(line) || IsComment(line)) continue;
    const size_t n = SplitWhitespace(line).size();
    if (n == 8) return ReadTumTrajectory(path);
    Trajectory traj;
    traj.poses = ReadKittiPoses(path);
    return traj;
  }
  ThrowInputError(path, 0, "no poses in file (empty)");
}

std::string FormatKittiPoses(const std::vector<Pose>& poses) {
  std::string out;
  out.reserve(poses.size() * 160);
  char buf[64];
  for (const Pose& T : poses) {
    const Eigen::Matrix4d& M = T.matrix();
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) {
        std::snprintf(buf, sizeof(buf), "%.9e", M(r, c));
        if (r + c > 0) out += ' ';
        out += buf;
      }
    }
    out += '\n';
  }
  return out;
}

std::string FormatTumTrajectory(const Trajectory& trajectory) {
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    const Pose& T = trajectory.poses[i];
    const double t = i < trajectory.timestamps.size() ? trajectory.timestamps[i] : 0.1 * i;
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d p = T.translation();
    std::snprintf(buf, sizeof(buf), "%.6f %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", t, p.x(), p.y(),
                  p.z(), q.x(), q.y(), q.z(), q.w());
    out += buf;
  }
  return out;
}

void WriteKittiPoses(const std::string& path, const std::vector<Pose>& poses) {
  WriteFileAtomically(path, FormatKittiPoses(poses));
}

void WriteTumTrajectory(const std::string& path, const Trajectory& trajectory) {
  WriteFileAtomically(path, FormatTumTrajectory(trajectory));
}

void WriteTrajectory(const std::string& path, const Trajectory& trajectory,
                     TrajectoryFormat format) {
  if (format == TrajectoryFormat::kTum) {
    WriteTumTrajectory(path, trajectory);
  } else {
    WriteKittiPoses(path, trajectory.poses);
  }
}

}  // namespace stereovo
