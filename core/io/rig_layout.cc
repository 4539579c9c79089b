#include "core/io/rig_layout.h"

#include <cmath>
#include <filesystem>

#include <yaml-cpp/yaml.h>

#include "core/io/image_folder.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

[[noreturn]] void FailKey(const std::string& path, const std::string& key,
                          const std::string& message) {
  ThrowInputError(path, 0, "key '" + key + "': " + message);
}

YAML::Node Child(const YAML::Node& map, const std::string& name, const std::string& path,
                 const std::string& key) {
  const YAML::Node node = map[name];
  if (!node.IsDefined() || node.IsNull()) FailKey(path, key, "missing");
  return node;
}

std::string Text(const YAML::Node& map, const std::string& name, const std::string& path,
                 const std::string& key) {
  const YAML::Node node = Child(map, name, path, key);
  if (!node.IsScalar()) FailKey(path, key, "expected a word");
  return node.Scalar();
}

double Number(const YAML::Node& node, const std::string& path, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    FailKey(path, key, "expected finite numbers");
  }
  return v;
}

std::vector<double> Numbers(const YAML::Node& map, const std::string& name, const std::string& path,
                            const std::string& key, size_t count) {
  const YAML::Node node = Child(map, name, path, key);
  if (!node.IsSequence()) FailKey(path, key, "expected a list of numbers");
  std::vector<double> values;
  for (const YAML::Node& item : node) values.push_back(Number(item, path, key));
  if (count != 0 && values.size() != count) {
    FailKey(path, key,
            "expected " + std::to_string(count) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

// Four rows of four numbers, the last 0 0 0 1, a rotation in the top left.
Pose Transform(const YAML::Node& map, const std::string& name, const std::string& path,
               const std::string& key) {
  const YAML::Node node = Child(map, name, path, key);
  if (!node.IsSequence() || node.size() != 4)
    FailKey(path, key, "expected four rows of four numbers");
  Eigen::Matrix4d T;
  for (size_t r = 0; r < 4; ++r) {
    if (!node[r].IsSequence() || node[r].size() != 4) {
      FailKey(path, key, "expected four rows of four numbers");
    }
    for (size_t c = 0; c < 4; ++c) {
      T(static_cast<int>(r), static_cast<int>(c)) = Number(node[r][c], path, key);
    }
  }
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) FailKey(path, key, "last row must be 0 0 0 1");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() <= 0.0) {
    FailKey(path, key, "the rotation part is not a rotation");
  }
  Pose out = Pose::Identity();
  out.linear() = NearestRotation(R);
  out.translation() = T.topRightCorner<3, 1>();
  return out;
}

CameraCalibration ReadKalibrCamera(const YAML::Node& cam, const std::string& path,
                                   const std::string& name) {
  CameraCalibration c;
  const std::string model = Text(cam, "camera_model", path, name + ".camera_model");
  if (model != "pinhole") {
    FailKey(path, name + ".camera_model", "'" + model + "' is not supported (pinhole is)");
  }
  const std::vector<double> k = Numbers(cam, "intrinsics", path, name + ".intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> res = Numbers(cam, "resolution", path, name + ".resolution", 2);
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  if (res[0] != c.width || res[1] != c.height) {
    FailKey(path, name + ".resolution", "expected two whole numbers");
  }
  const std::string distortion = Text(cam, "distortion_model", path, name + ".distortion_model");
  if (!ParseDistortionModel(distortion, &c.distortion)) {
    FailKey(path, name + ".distortion_model",
            "unknown model '" + distortion + "' (radtan, equidistant or none)");
  }
  if (c.distortion != DistortionModel::kNone || cam["distortion_coeffs"].IsDefined()) {
    c.coefficients = Numbers(cam, "distortion_coeffs", path, name + ".distortion_coeffs", 0);
  }
  if (c.distortion == DistortionModel::kNone) c.coefficients.clear();
  c.Validate(path + " (" + name + ")");
  return c;
}

}  // namespace

StereoRig ReadKalibrCamchain(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowInputError(path, 0, "camchain file is missing");
  YAML::Node root;
  try {
    root = YAML::LoadFile(path);
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) ThrowInputError(path, 0, "not a camchain (expected a map with cam0, cam1)");
  for (const char* cam : {"cam0", "cam1"}) {
    if (!root[cam].IsMap()) {
      FailKey(path, cam, "missing (a camchain names cam0 and cam1)");
    }
  }
  StereoRig rig;
  try {
    rig.cam0 = ReadKalibrCamera(root["cam0"], path, "cam0");
    rig.cam1 = ReadKalibrCamera(root["cam1"], path, "cam1");
    const Pose T_c1_c0 = Transform(root["cam1"], "T_cn_cnm1", path, "cam1.T_cn_cnm1");
    rig.T_cam0_cam1 = T_c1_c0.inverse();
    if (root["cam0"]["T_cam_imu"].IsDefined()) {
      rig.T_body_cam0 = Transform(root["cam0"], "T_cam_imu", path, "cam0.T_cam_imu").inverse();
    }
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, 0, std::string("malformed camchain: ") + e.what());
  }
  rig.Validate(path);
  return rig;
}

bool IsRigLayout(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(fs::path(dir) / "left", ec) &&
         fs::is_directory(fs::path(dir) / "right", ec);
}

StereoSequence OpenRigSequence(const std::string& dir, const std::string& camchain) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowInputError(dir, 0, "sequence folder does not exist");
  const fs::path root(dir);
  const std::string chain = camchain.empty() ? (root / "camchain.yaml").string() : camchain;
  if (!fs::is_regular_file(chain, ec)) {
    ThrowInputError(chain, 0, "camchain file is missing (give the calibration with --rig)");
  }
  SequenceContents contents;
  contents.dir = dir;
  contents.layout = "rig";
  contents.rig = ReadKalibrCamchain(chain);
  contents.calibration_source = chain;
  contents.left_paths = ListImageFolder((root / "left").string(), /*numbered=*/false);
  contents.right_paths = ListImageFolder((root / "right").string(), /*numbered=*/false);
  const size_t n = contents.left_paths.size();
  if (n != contents.right_paths.size()) {
    ThrowInputError(dir, 0,
                    "left and right image counts differ: left has " + std::to_string(n) +
                        ", right has " + std::to_string(contents.right_paths.size()));
  }
  const std::string times = (root / "times.txt").string();
  if (fs::is_regular_file(times, ec)) {
    // Plain decimals are kept to the nanosecond for the TUM output.
    contents.timestamps = ReadTimesFile(times, &contents.timestamps_ns);
    contents.has_times = true;
    if (contents.timestamps.size() != n) {
      ThrowInputError(times, 0,
                      "has " + std::to_string(contents.timestamps.size()) + " timestamps for " +
                          std::to_string(n) + " frames");
    }
  } else {
    contents.timestamps.resize(n);
    for (size_t i = 0; i < n; ++i) contents.timestamps[i] = 0.1 * static_cast<double>(i);
  }
  return StereoSequence::Open(std::move(contents));
}

}  // namespace stereovo
