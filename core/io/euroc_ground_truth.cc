#include "core/io/euroc_ground_truth.h"

#include <filesystem>
#include <vector>

#include "core/config/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

constexpr size_t kPoseColumns = 8;     // timestamp, position, quaternion
constexpr size_t kAllColumns = 8 + 9;  // and velocity, gyroscope bias, accelerometer bias

}  // namespace

Trajectory ReadEurocGroundTruth(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  Trajectory traj;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (IsBlank(lines[i]) || IsComment(lines[i])) continue;
    const std::vector<std::string> fields = SplitCommas(lines[i]);
    if (fields.size() != kPoseColumns && fields.size() != kAllColumns) {
      ThrowInputError(path, line_no,
                      "EuRoC ground-truth row must have 8 or 17 comma-separated fields "
                      "(timestamp_ns, p x y z, q w x y z[, v, bw, ba]), found " +
                          std::to_string(fields.size()));
    }
    int64_t ns = 0;
    if (!ParseNonNegativeInt64(fields[0], &ns)) {
      ThrowInputError(
          path, line_no,
          "timestamp must be an integer number of nanoseconds, got '" + fields[0] + "'");
    }
    std::vector<double> v(fields.size(), 0.0);
    for (size_t k = 1; k < fields.size(); ++k) {
      if (!ParseFiniteDouble(fields[k], &v[k])) {
        ThrowInputError(
            path, line_no,
            "field " + std::to_string(k + 1) + ": not a finite number: '" + fields[k] + "'");
      }
    }
    const Eigen::Quaterniond q(v[4], v[5], v[6], v[7]);  // w, x, y, z
    if (q.norm() < 1e-9) ThrowInputError(path, line_no, "zero quaternion");
    Pose T = Pose::Identity();
    T.linear() = q.normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
    traj.timestamps_ns.push_back(ns);
    traj.timestamps.push_back(static_cast<double>(ns) * 1e-9);
    traj.poses.push_back(T);
  }
  if (traj.poses.empty()) ThrowInputError(path, 0, "no poses in file (empty)");
  return traj;
}

std::string ResolveGroundTruthPath(const std::string& path) {
  std::error_code ec;
  if (!fs::is_directory(path, ec)) return path;
  const fs::path dir(path);
  for (const fs::path& candidate : {dir / "mav0" / "state_groundtruth_estimate0" / "data.csv",
                                    dir / "state_groundtruth_estimate0" / "data.csv"}) {
    if (fs::is_regular_file(candidate, ec)) return candidate.string();
  }
  ThrowInputError(path, 0,
                  "folder holds no ground truth (looked for mav0/state_groundtruth_estimate0/"
                  "data.csv and state_groundtruth_estimate0/data.csv)");
}

}  // namespace stereovo
