#include "core/io/kitti_oxts.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/config/text_parsing.h"
#include "core/io/kitti_raw_calib.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

constexpr double kEarthRadiusM = 6378137.0;
constexpr double kPi = 3.14159265358979323846;

// "R: 9 numbers" and "T: 3 numbers" of calib_imu_to_velo.txt / calib_velo_to_cam.txt.
Pose ReadRigidCalib(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::map<std::string, std::vector<double>> values;
  for (size_t i = 0; i < lines.size(); ++i) {
    std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    if (tokens.empty()) continue;
    const std::string key = tokens.front();
    if (key != "R:" && key != "T:") continue;
    tokens.erase(tokens.begin());
    std::vector<double> numbers;
    std::string bad;
    const size_t want = key == "R:" ? 9 : 3;
    if (!ParseNumbers(tokens, &numbers, &bad) || numbers.size() != want) {
      ThrowInputError(path, static_cast<int>(i) + 1,
                      key.substr(0, 1) + " must have " + std::to_string(want) + " numbers");
    }
    values[key] = numbers;
  }
  for (const char* key : {"R:", "T:"}) {
    if (!values.count(key)) ThrowInputError(path, 0, std::string("no ") + key + " line");
  }
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = values["R:"][static_cast<size_t>(3 * r + c)];
  }
  Pose T = Pose::Identity();
  T.linear() = NearestRotation(R);
  T.translation() = Eigen::Vector3d(values["T:"][0], values["T:"][1], values["T:"][2]);
  return T;
}

fs::path OxtsFolderOf(const std::string& path) {
  std::error_code ec;
  const fs::path p = fs::absolute(fs::path(path), ec).lexically_normal();
  if (fs::is_directory(p / "oxts" / "data", ec)) return p / "oxts";
  return p;
}

}  // namespace

OxtsPacket ReadOxtsPacket(const std::string& path) {
  std::vector<double> numbers;
  const std::vector<std::string> lines = ReadLines(path);
  for (size_t i = 0; i < lines.size(); ++i) {
    const std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    if (tokens.empty()) continue;
    std::vector<double> values;
    std::string bad;
    if (!ParseNumbers(tokens, &values, &bad)) {
      ThrowInputError(path, static_cast<int>(i) + 1, "not a number: '" + bad + "'");
    }
    numbers.insert(numbers.end(), values.begin(), values.end());
  }
  if (numbers.size() != 30) {
    ThrowInputError(path, 0,
                    "an OXTS packet has 30 numbers, found " + std::to_string(numbers.size()));
  }
  OxtsPacket p{numbers[0], numbers[1], numbers[2], numbers[3], numbers[4], numbers[5]};
  if (std::abs(p.lat_deg) >= 90.0) ThrowInputError(path, 0, "latitude must be within (-90, 90)");
  return p;
}

std::vector<Pose> OxtsToImuPoses(const std::vector<OxtsPacket>& packets) {
  std::vector<Pose> poses;
  if (packets.empty()) return poses;
  const double scale = std::cos(packets.front().lat_deg * kPi / 180.0);
  Pose first_inverse = Pose::Identity();
  for (size_t i = 0; i < packets.size(); ++i) {
    const OxtsPacket& p = packets[i];
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(
        scale * p.lon_deg * kPi * kEarthRadiusM / 180.0,
        scale * kEarthRadiusM * std::log(std::tan((90.0 + p.lat_deg) * kPi / 360.0)), p.alt_m);
    T.linear() = (Eigen::AngleAxisd(p.yaw, Eigen::Vector3d::UnitZ()) *
                  Eigen::AngleAxisd(p.pitch, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(p.roll, Eigen::Vector3d::UnitX()))
                     .toRotationMatrix();
    if (i == 0) first_inverse = T.inverse();
    poses.push_back(first_inverse * T);
  }
  return poses;
}

Pose KittiCamFromImu(const std::string& day_dir) {
  const fs::path day(day_dir);
  const StereoRig rig = LoadKittiRawCalib((day / "calib_cam_to_cam.txt").string());
  Pose R_rect = Pose::Identity();
  R_rect.linear() = rig.rectification->R_left;
  const Pose T_velo_imu = ReadRigidCalib((day / "calib_imu_to_velo.txt").string());
  const Pose T_cam_velo = ReadRigidCalib((day / "calib_velo_to_cam.txt").string());
  return R_rect * T_cam_velo * T_velo_imu;
}

Trajectory ReadKittiOxtsGroundTruth(const std::string& oxts_dir) {
  const fs::path oxts = OxtsFolderOf(oxts_dir);
  std::error_code ec;
  if (!fs::is_directory(oxts / "data", ec)) {
    ThrowInputError((oxts / "data").string(), 0, "folder of OXTS packets is missing");
  }
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(oxts / "data", ec)) {
    if (entry.path().extension() == ".txt") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) ThrowInputError((oxts / "data").string(), 0, "holds no packet (.txt)");
  const std::string times_path = (oxts / "timestamps.txt").string();
  if (!fs::is_regular_file(times_path, ec)) {
    ThrowInputError(times_path, 0, "timestamps file is missing");
  }
  Trajectory gt;
  gt.timestamps_ns = ReadKittiDateTimes(times_path);
  if (gt.timestamps_ns.size() != files.size()) {
    ThrowInputError(times_path, 0,
                    "has " + std::to_string(gt.timestamps_ns.size()) + " timestamps for " +
                        std::to_string(files.size()) + " packets");
  }
  std::vector<OxtsPacket> packets;
  packets.reserve(files.size());
  for (const std::string& f : files) packets.push_back(ReadOxtsPacket(f));
  // DAY/DRIVE/oxts: the day's calibration is two folders up.
  const Pose T_cam_imu = KittiCamFromImu(oxts.parent_path().parent_path().string());
  const Pose T_imu_cam = T_cam_imu.inverse();
  for (const Pose& T_imu : OxtsToImuPoses(packets)) {
    gt.poses.push_back(T_cam_imu * T_imu * T_imu_cam);
  }
  for (const int64_t ns : gt.timestamps_ns) gt.timestamps.push_back(static_cast<double>(ns) * 1e-9);
  return gt;
}

bool IsKittiOxtsFolder(const std::string& path) {
  std::error_code ec;
  const fs::path oxts = OxtsFolderOf(path);
  return fs::is_directory(oxts / "data", ec) && fs::is_regular_file(oxts / "timestamps.txt", ec);
}

}  // namespace stereovo
