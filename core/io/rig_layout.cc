#include "core/io/rig_layout.h"

#include <filesystem>

#include "core/io/calibration_yaml.h"
#include "core/io/image_folder.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

CameraCalibration ReadKalibrCamera(const YAML::Node& cam, const std::string& path,
                                   const std::string& name) {
  CameraCalibration c;
  const std::string model = YamlText(cam, "camera_model", path, name + ".camera_model");
  if (model != "pinhole") {
    ThrowKeyError(path, name + ".camera_model", "'" + model + "' is not supported (pinhole is)");
  }
  const std::vector<double> k = YamlNumbers(cam, "intrinsics", path, name + ".intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> res = YamlNumbers(cam, "resolution", path, name + ".resolution", 2);
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  if (res[0] != c.width || res[1] != c.height) {
    ThrowKeyError(path, name + ".resolution", "expected two whole numbers");
  }
  const std::string distortion =
      YamlText(cam, "distortion_model", path, name + ".distortion_model");
  if (!ParseDistortionModel(distortion, &c.distortion)) {
    ThrowKeyError(path, name + ".distortion_model",
                  "unknown model '" + distortion + "' (radtan, equidistant or none)");
  }
  if (c.distortion != DistortionModel::kNone || HasKey(cam, "distortion_coeffs")) {
    c.coefficients = YamlNumbers(cam, "distortion_coeffs", path, name + ".distortion_coeffs", 0);
  }
  if (c.distortion == DistortionModel::kNone) c.coefficients.clear();
  c.Validate(path + " (" + name + ")");
  return c;
}

}  // namespace

StereoRig ReadKalibrCamchain(const std::string& path) {
  const YAML::Node root = LoadCalibrationYaml(path);
  for (const char* cam : {"cam0", "cam1"}) {
    if (!HasKey(root, cam) || !root[cam].IsMap()) {
      ThrowKeyError(path, cam, "missing (a camchain names cam0 and cam1)");
    }
  }
  StereoRig rig;
  try {
    rig.cam0 = ReadKalibrCamera(root["cam0"], path, "cam0");
    rig.cam1 = ReadKalibrCamera(root["cam1"], path, "cam1");
    const Pose T_c1_c0 = YamlTransform(root["cam1"], "T_cn_cnm1", path, "cam1.T_cn_cnm1");
    rig.T_cam0_cam1 = T_c1_c0.inverse();
    if (HasKey(root["cam0"], "T_cam_imu")) {
      rig.T_body_cam0 = YamlTransform(root["cam0"], "T_cam_imu", path, "cam0.T_cam_imu").inverse();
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
  // Plain decimals are kept to the nanosecond for the TUM output.
  ReadSequenceTimes((root / "times.txt").string(), /*exact_ns=*/true, &contents);
  return StereoSequence::Open(std::move(contents));
}

}  // namespace stereovo
