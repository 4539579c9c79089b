#include "core/io/trajectory_io.h"

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "core/config/text_parsing.h"
#include "core/io/atomic_file.h"
#include "core/io/euroc_ground_truth.h"
#include "core/util/error.h"

namespace stereovo {

TrajectoryFormat ParseTrajectoryFormat(const std::string& name) {
  if (name == "kitti") return TrajectoryFormat::kKitti;
  if (name == "tum") return TrajectoryFormat::kTum;
  throw InputError("--format must be 'kitti' or 'tum', got '" + name + "'");
}

namespace {

struct NumberRow {
  int line_no = 0;
  std::string first_token;  // as written, for times that must be read exactly
  std::vector<double> values;
};

// Reads lines of exactly `count` finite numbers, skipping blank and comment lines.
std::vector<NumberRow> ReadNumberRows(const std::string& path, size_t count,
                                      const char* format_name) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<NumberRow> rows;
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
    rows.push_back({line_no, tokens[0], std::move(values)});
  }
  if (rows.empty()) ThrowInputError(path, 0, "no poses in file (empty)");
  return rows;
}

// The first data line's text, or empty.
std::string FirstDataLine(const std::vector<std::string>& lines) {
  for (const std::string& line : lines) {
    if (!IsBlank(line) && !IsComment(line)) return line;
  }
  return "";
}

}  // namespace

std::vector<int64_t> TimestampsInNs(const Trajectory& trajectory) {
  if (!trajectory.timestamps_ns.empty()) return trajectory.timestamps_ns;
  std::vector<int64_t> ns;
  ns.reserve(trajectory.timestamps.size());
  for (const double t : trajectory.timestamps) {
    if (!(std::fabs(t) < 9.2e9)) {
      throw InputError("time " + std::to_string(t) + " s is out of range (beyond 9.2e9 s)");
    }
    ns.push_back(std::llround(t * 1e9));
  }
  return ns;
}

std::string FormatNsAsSeconds(int64_t ns) {
  // In unsigned arithmetic, so that the most negative value has a magnitude too.
  const uint64_t magnitude = ns < 0 ? 0 - static_cast<uint64_t>(ns) : static_cast<uint64_t>(ns);
  char buf[48];
  std::snprintf(buf, sizeof(buf), "%s%llu.%09llu", ns < 0 ? "-" : "",
                static_cast<unsigned long long>(magnitude / 1000000000u),
                static_cast<unsigned long long>(magnitude % 1000000000u));
  return buf;
}

std::vector<Pose> ReadKittiPoses(const std::string& path) {
  const auto rows = ReadNumberRows(path, 12, "KITTI");
  std::vector<Pose> poses;
  poses.reserve(rows.size());
  for (const auto& r : rows) poses.push_back(PoseFromRowMajor3x4(r.values.data()));
  return poses;
}

Trajectory ReadTumTrajectory(const std::string& path) {
  const auto rows = ReadNumberRows(path, 8, "TUM");
  Trajectory traj;
  bool exact_times = true;
  for (size_t i = 0; i < rows.size(); ++i) {
    const std::vector<double>& r = rows[i].values;
    Eigen::Quaterniond q(r[7], r[4], r[5], r[6]);
    if (q.norm() < 1e-9) {
      ThrowInputError(path, rows[i].line_no, "zero quaternion in pose " + std::to_string(i));
    }
    Pose T = Pose::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(r[1], r[2], r[3]);
    traj.timestamps.push_back(r[0]);
    traj.poses.push_back(T);
    int64_t ns = 0;
    exact_times = exact_times && ParseDecimalSecondsAsNs(rows[i].first_token, &ns);
    if (exact_times) traj.timestamps_ns.push_back(ns);
  }
  if (!exact_times) traj.timestamps_ns.clear();
  return traj;
}

Trajectory ReadTrajectory(const std::string& path) {
  const std::string line = FirstDataLine(ReadLines(path));
  if (line.empty()) ThrowInputError(path, 0, "no poses in file (empty)");
  if (line.find(',') != std::string::npos ||
      std::filesystem::path(path).extension().string() == ".csv") {
    return ReadEurocGroundTruth(path);
  }
  if (SplitWhitespace(line).size() == 8) return ReadTumTrajectory(path);
  Trajectory traj;
  traj.poses = ReadKittiPoses(path);
  return traj;
}

std::vector<double> ReadTimesFile(const std::string& path, std::vector<int64_t>* exact_ns) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<double> times;
  std::vector<int64_t> times_ns;
  bool exact = true;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (IsBlank(lines[i])) continue;
    const std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    double t = 0.0;
    if (tokens.size() != 1 || !ParseFiniteDouble(tokens[0], &t)) {
      ThrowInputError(path, line_no, "expected one finite number (seconds)");
    }
    if (!times.empty() && t < times.back()) {
      ThrowInputError(path, line_no, "timestamps must not decrease");
    }
    times.push_back(t);
    int64_t ns = 0;
    exact = exact && ParseDecimalSecondsAsNs(tokens[0], &ns);
    if (exact) times_ns.push_back(ns);
  }
  if (times.empty()) ThrowInputError(path, 0, "no timestamps in file (empty)");
  if (exact_ns != nullptr) *exact_ns = exact ? std::move(times_ns) : std::vector<int64_t>();
  return times;
}

void ReadTimesInto(const std::string& path, Trajectory* trajectory) {
  std::vector<int64_t> times_ns;
  std::vector<double> times = ReadTimesFile(path, &times_ns);
  if (times.size() != trajectory->poses.size()) {
    ThrowInputError(path, 0,
                    "has " + std::to_string(times.size()) + " timestamps for " +
                        std::to_string(trajectory->poses.size()) + " poses");
  }
  trajectory->timestamps = std::move(times);
  trajectory->timestamps_ns = std::move(times_ns);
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
  const bool exact_times = !trajectory.timestamps_ns.empty();
  if (exact_times && trajectory.timestamps_ns.size() != trajectory.poses.size()) {
    throw std::invalid_argument(
        "FormatTumTrajectory: " + std::to_string(trajectory.timestamps_ns.size()) +
        " timestamps_ns for " + std::to_string(trajectory.poses.size()) + " poses");
  }
  std::string out = "# timestamp tx ty tz qx qy qz qw\n";
  char buf[256];
  for (size_t i = 0; i < trajectory.poses.size(); ++i) {
    const Pose& T = trajectory.poses[i];
    const Eigen::Quaterniond q(T.linear());
    const Eigen::Vector3d p = T.translation();
    if (exact_times) {
      out += FormatNsAsSeconds(trajectory.timestamps_ns[i]);
    } else {
      const double t = i < trajectory.timestamps.size() ? trajectory.timestamps[i] : 0.1 * i;
      std::snprintf(buf, sizeof(buf), "%.6f", t);
      out += buf;
    }
    std::snprintf(buf, sizeof(buf), " %.9f %.9f %.9f %.9f %.9f %.9f %.9f\n", p.x(), p.y(), p.z(),
                  q.x(), q.y(), q.z(), q.w());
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
