#include "core/io/kitti_raw_calib.h"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <map>
#include <vector>

#include "core/config/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

struct Entry {
  std::vector<double> values;
  int line = 0;
};

std::map<std::string, Entry> ReadEntries(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::map<std::string, Entry> entries;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    if (tokens.empty() || tokens.front().empty() || tokens.front().back() != ':') continue;
    const std::string key = tokens.front().substr(0, tokens.front().size() - 1);
    tokens.erase(tokens.begin());
    Entry e;
    e.line = static_cast<int>(i) + 1;
    std::string bad;
    // calib_time and corner_dist are not matrices; a malformed matrix is caught when needed.
    if (!ParseNumbers(tokens, &e.values, &bad)) e.values.clear();
    entries[key] = e;
  }
  return entries;
}

const Entry& Need(const std::map<std::string, Entry>& entries, const std::string& path,
                  const std::string& key, size_t count) {
  const auto it = entries.find(key);
  if (it == entries.end()) ThrowInputError(path, 0, "no " + key + " entry");
  if (it->second.values.size() != count) {
    ThrowInputError(path, it->second.line,
                    key + " must have " + std::to_string(count) + " numbers, found " +
                        std::to_string(it->second.values.size()) + " (or one is not a number)");
  }
  return it->second;
}

// "K_00" and the like: `name` and the camera's two-digit number.
std::string CameraKey(const std::string& name, int camera) {
  char digits[16];
  std::snprintf(digits, sizeof(digits), "_%02d", camera);
  return name + digits;
}

Eigen::Matrix3d Matrix3(const std::vector<double>& v) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) m(r, c) = v[static_cast<size_t>(3 * r + c)];
  }
  return m;
}

Eigen::Matrix<double, 3, 4> Matrix34(const std::vector<double>& v) {
  Eigen::Matrix<double, 3, 4> m;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) m(r, c) = v[static_cast<size_t>(4 * r + c)];
  }
  return m;
}

// Camera `camera`'s raw calibration, its extrinsics from camera 00 and its rectification.
CameraCalibration RawCamera(const std::map<std::string, Entry>& entries, const std::string& path,
                            int camera, Pose* T_cam_cam00, Eigen::Matrix3d* R_rect,
                            Eigen::Matrix<double, 3, 4>* P_rect, int* rect_width,
                            int* rect_height) {
  const std::vector<double>& s = Need(entries, path, CameraKey("S", camera), 2).values;
  const std::vector<double>& k = Need(entries, path, CameraKey("K", camera), 9).values;
  const std::vector<double>& d = Need(entries, path, CameraKey("D", camera), 5).values;
  CameraCalibration c;
  c.width = static_cast<int>(std::lround(s[0]));
  c.height = static_cast<int>(std::lround(s[1]));
  c.fx = k[0];
  c.fy = k[4];
  c.cx = k[2];
  c.cy = k[5];
  c.distortion = DistortionModel::kRadtan;
  c.coefficients = d;
  c.Validate(path + " (" + CameraKey("K", camera) + ")");
  const Entry& r = Need(entries, path, CameraKey("R", camera), 9);
  const std::vector<double>& t = Need(entries, path, CameraKey("T", camera), 3).values;
  T_cam_cam00->linear() = NearestRotation(Matrix3(r.values));
  T_cam_cam00->translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  const std::vector<double>& sr = Need(entries, path, CameraKey("S_rect", camera), 2).values;
  *rect_width = static_cast<int>(std::lround(sr[0]));
  *rect_height = static_cast<int>(std::lround(sr[1]));
  *R_rect = NearestRotation(Matrix3(Need(entries, path, CameraKey("R_rect", camera), 9).values));
  const Entry& p = Need(entries, path, CameraKey("P_rect", camera), 12);
  *P_rect = Matrix34(p.values);
  if (!((*P_rect)(0, 0) > 0.0) || !((*P_rect)(1, 1) > 0.0)) {
    ThrowInputError(path, p.line, CameraKey("P_rect", camera) + ": focal length must be positive");
  }
  return c;
}

}  // namespace

StereoRig LoadKittiRawCalib(const std::string& path, int left_camera, int right_camera) {
  const std::map<std::string, Entry> entries = ReadEntries(path);
  StereoRig rig;
  PublishedRectification rect;
  Pose T_left_cam00 = Pose::Identity(), T_right_cam00 = Pose::Identity();
  int w0 = 0, h0 = 0, w1 = 0, h1 = 0;
  rig.cam0 =
      RawCamera(entries, path, left_camera, &T_left_cam00, &rect.R_left, &rect.P_left, &w0, &h0);
  rig.cam1 = RawCamera(entries, path, right_camera, &T_right_cam00, &rect.R_right, &rect.P_right,
                       &w1, &h1);
  if (w0 != w1 || h0 != h1) {
    ThrowInputError(path, 0, "the two cameras' S_rect sizes differ");
  }
  rect.width = w0;
  rect.height = h0;
  // x_xx = R_xx x_00 + T_xx: cam1 coordinates into cam0's are T_left_cam00 * T_right_cam00^-1.
  rig.T_cam0_cam1 = T_left_cam00 * T_right_cam00.inverse();
  rig.rectification = rect;
  rig.Validate(path);
  return rig;
}

bool ParseKittiDateTime(const std::string& text, int64_t* ns) {
  // YYYY-MM-DD HH:MM:SS[.f...]
  int year, month, day, hour, minute, second, used = 0;
  if (std::sscanf(text.c_str(), "%4d-%2d-%2d %2d:%2d:%2d%n", &year, &month, &day, &hour, &minute,
                  &second, &used) != 6 ||
      used != 19) {
    return false;
  }
  if (month < 1 || month > 12 || day < 1 || day > 31 || hour > 23 || minute > 59 || second > 60 ||
      hour < 0 || minute < 0 || second < 0 || year < 1970) {
    return false;
  }
  int64_t fraction = 0;
  size_t i = static_cast<size_t>(used);
  if (i < text.size() && text[i] == '.') {
    int digits = 0;
    for (++i; i < text.size() && std::isdigit(static_cast<unsigned char>(text[i])); ++i) {
      if (++digits > 9) return false;
      fraction = fraction * 10 + (text[i] - '0');
    }
    if (digits == 0) return false;
    for (; digits < 9; ++digits) fraction *= 10;
  }
  while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  if (i != text.size()) return false;
  // Days from 1970-01-01 of the civil date (H. Hinnant's days_from_civil).
  const int y = year - (month <= 2 ? 1 : 0);
  const int era = y / 400;
  const int yoe = y - era * 400;
  const int doy = (153 * (month + (month > 2 ? -3 : 9)) + 2) / 5 + day - 1;
  const int doe = yoe * 365 + yoe / 4 - yoe / 100 + doy;
  const int64_t days = static_cast<int64_t>(era) * 146097 + doe - 719468;
  *ns = ((days * 24 + hour) * 60 + minute) * 60 * 1000000000LL + second * 1000000000LL + fraction;
  return true;
}

std::vector<int64_t> ReadKittiDateTimes(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<int64_t> times;
  for (size_t i = 0; i < lines.size(); ++i) {
    if (SplitWhitespace(lines[i]).empty()) continue;
    int64_t ns = 0;
    if (!ParseKittiDateTime(lines[i], &ns)) {
      ThrowInputError(
          path, static_cast<int>(i) + 1,
          "not a date-time of the form YYYY-MM-DD HH:MM:SS.fffffffff: '" + lines[i] + "'");
    }
    if (!times.empty() && ns <= times.back()) {
      ThrowInputError(path, static_cast<int>(i) + 1, "time does not increase");
    }
    times.push_back(ns);
  }
  return times;
}

}  // namespace stereovo
