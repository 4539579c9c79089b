#include "core/io/loop_file.h"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "core/config/text_parsing.h"
#include "core/io/atomic_file.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr const char* kHeader = "# stereovo loops v1";
constexpr const char* kColumns = "# kf_a kf_b frame_a frame_b inliers ratio tx ty tz qx qy qz qw";
constexpr size_t kColumnCount = 13;
constexpr double kUnitTolerance = 1e-6;  // of the quaternion's norm and of R^T R - I

// What is wrong with the entry's ids, inlier count and ratio, or "" when nothing is.
std::string EntryProblem(const LoopFileEntry& e) {
  if (e.keyframe_a < 0 || e.keyframe_b < 0) return "negative keyframe id";
  if (e.frame_a < 0 || e.frame_b < 0) return "negative frame index";
  if (e.keyframe_a >= e.keyframe_b) {
    return "kf_a " + std::to_string(e.keyframe_a) + " must be less than kf_b " +
           std::to_string(e.keyframe_b);
  }
  if (e.frame_a >= e.frame_b) {
    return "frame_a " + std::to_string(e.frame_a) + " must be less than frame_b " +
           std::to_string(e.frame_b);
  }
  if (e.inliers < 1) return "inliers must be at least 1, got " + std::to_string(e.inliers);
  if (!(e.inlier_ratio > 0.0 && e.inlier_ratio <= 1.0)) {
    char buf[80];
    std::snprintf(buf, sizeof(buf), "ratio must be in (0, 1], got %.17g", e.inlier_ratio);
    return buf;
  }
  return "";
}

// The rotation as a unit quaternion with qw >= 0, so that a rotation has one text.
Eigen::Quaterniond CanonicalQuaternion(const Eigen::Matrix3d& R) {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  return q;
}

void CheckWritable(const LoopFileEntry& e, size_t index) {
  std::string problem = EntryProblem(e);
  const Eigen::Matrix3d R = e.T_a_b.linear();
  if (problem.empty() && !e.T_a_b.matrix().allFinite()) problem = "T_a_b is not finite";
  if (problem.empty() &&
      ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > kUnitTolerance ||
       R.determinant() < 0.0)) {
    problem = "T_a_b's linear part is not a rotation";
  }
  if (!problem.empty()) {
    throw std::invalid_argument("WriteLoopFile: loop " + std::to_string(index) + ": " + problem);
  }
}

// Parses a whole token as an int ("-3" included; "3.0", "3x" and overflow are not).
bool ParseInt(const std::string& token, int* value) {
  const char* end = token.data() + token.size();
  const auto [ptr, ec] = std::from_chars(token.data(), end, *value);
  return ec == std::errc() && ptr == end;
}

// Parses a whole token as a finite double. Unlike ParseFiniteDouble it takes a value that
// underflows to a subnormal or zero, so that every finite double %.17g writes reads back.
bool ParseDouble(const std::string& token, double* value) {
  if (token.empty()) return false;
  char* end = nullptr;
  const double v = std::strtod(token.c_str(), &end);
  if (end != token.c_str() + token.size() || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

LoopFileEntry ParseLoopLine(const std::string& path, int line_no, const std::string& line) {
  const std::vector<std::string> tokens = SplitWhitespace(line);
  if (tokens.size() != kColumnCount) {
    ThrowInputError(path, line_no,
                    "a loop line has " + std::to_string(kColumnCount) +
                        " columns (kf_a kf_b frame_a frame_b inliers ratio tx ty tz qx qy qz "
                        "qw), found " +
                        std::to_string(tokens.size()));
  }
  LoopFileEntry e;
  int* const ints[5] = {&e.keyframe_a, &e.keyframe_b, &e.frame_a, &e.frame_b, &e.inliers};
  const char* const int_names[5] = {"kf_a", "kf_b", "frame_a", "frame_b", "inliers"};
  for (int i = 0; i < 5; ++i) {
    if (!ParseInt(tokens[i], ints[i])) {
      ThrowInputError(path, line_no,
                      std::string(int_names[i]) + " is not an integer: '" + tokens[i] + "'");
    }
  }
  double v[8];
  for (int i = 0; i < 8; ++i) {
    if (!ParseDouble(tokens[5 + i], &v[i])) {
      ThrowInputError(path, line_no, "not a finite number: '" + tokens[5 + i] + "'");
    }
  }
  e.inlier_ratio = v[0];
  const std::string problem = EntryProblem(e);
  if (!problem.empty()) ThrowInputError(path, line_no, problem);
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
  if (std::abs(q.norm() - 1.0) > kUnitTolerance) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "the quaternion is not a unit quaternion (norm %.9g)",
                  q.norm());
    ThrowInputError(path, line_no, buf);
  }
  e.T_a_b = Pose::Identity();
  e.T_a_b.linear() = q.normalized().toRotationMatrix();
  e.T_a_b.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
  return e;
}

}  // namespace

std::string FormatLoopFile(const std::vector<LoopFileEntry>& loops) {
  std::string out = std::string(kHeader) + "\n" + kColumns + "\n";
  char buf[512];
  for (size_t i = 0; i < loops.size(); ++i) {
    const LoopFileEntry& e = loops[i];
    CheckWritable(e, i);
    const Eigen::Vector3d t = e.T_a_b.translation();
    const Eigen::Quaterniond q = CanonicalQuaternion(e.T_a_b.linear());
    std::snprintf(buf, sizeof(buf),
                  "%d %d %d %d %d %.17g %.17g %.17g %.17g %.17g %.17g %.17g %.17g\n", e.keyframe_a,
                  e.keyframe_b, e.frame_a, e.frame_b, e.inliers, e.inlier_ratio, t.x(), t.y(),
                  t.z(), q.x(), q.y(), q.z(), q.w());
    out += buf;
  }
  return out;
}

void WriteLoopFile(const std::string& path, const std::vector<LoopFileEntry>& loops) {
  WriteFileAtomically(path, FormatLoopFile(loops));
}

std::vector<LoopFileEntry> ReadLoopFile(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  const bool has_header =
      !lines.empty() && lines[0].substr(0, lines[0].find_last_not_of(" \t") + 1) == kHeader;
  if (!has_header) {
    ThrowInputError(path, lines.empty() ? 0 : 1,
                    std::string("not a loops file: the first line must be '") + kHeader + "'");
  }
  std::vector<LoopFileEntry> loops;
  for (size_t i = 1; i < lines.size(); ++i) {
    if (IsBlank(lines[i]) || IsComment(lines[i])) continue;
    loops.push_back(ParseLoopLine(path, static_cast<int>(i) + 1, lines[i]));
  }
  return loops;
}

}  // namespace stereovo
