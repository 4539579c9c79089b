#include "core/io/euroc_layout.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include "core/config/text_parsing.h"
#include "core/io/calibration_yaml.h"
#include "core/io/image_folder.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

fs::path MavRoot(const std::string& dir) {
  std::error_code ec;
  if (fs::is_directory(fs::path(dir) / "mav0" / "cam0", ec)) return fs::path(dir) / "mav0";
  return fs::path(dir);
}

struct CameraStream {
  std::vector<int64_t> times_ns;
  std::vector<std::string> paths;
};

// data.csv: "timestamp_ns,filename" a row, checked against the files of data/.
CameraStream ReadCameraCsv(const fs::path& cam_dir) {
  const std::string csv = (cam_dir / "data.csv").string();
  std::error_code ec;
  if (!fs::is_regular_file(csv, ec)) ThrowInputError(csv, 0, "missing (the camera's image list)");
  const fs::path data = cam_dir / "data";
  if (!fs::is_directory(data, ec)) ThrowInputError(data.string(), 0, "missing image folder");
  CameraStream stream;
  std::set<std::string> listed;
  const std::vector<std::string> lines = ReadLines(csv);
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (IsBlank(lines[i]) || IsComment(lines[i])) continue;
    const std::vector<std::string> fields = SplitCommas(lines[i]);
    int64_t ns = 0;
    if (fields.size() != 2 || !ParseNonNegativeInt64(fields[0], &ns) || fields[1].empty() ||
        fields[1].find('/') != std::string::npos) {
      ThrowInputError(csv, line_no, "expected 'timestamp_ns,filename'");
    }
    const std::string& name = fields[1];
    if (!stream.times_ns.empty() && ns <= stream.times_ns.back()) {
      ThrowInputError(csv, line_no, "timestamps must increase");
    }
    const fs::path image = data / name;
    if (!fs::is_regular_file(image, ec)) {
      ThrowInputError(csv, line_no, "names " + image.string() + ", which does not exist");
    }
    listed.insert(name);
    stream.times_ns.push_back(ns);
    stream.paths.push_back(image.string());
  }
  if (stream.paths.empty()) ThrowInputError(csv, 0, "no images listed");
  for (const auto& entry : fs::directory_iterator(data, ec)) {
    const std::string name = entry.path().filename().string();
    std::error_code file_ec;
    if (entry.is_regular_file(file_ec) && IsImageExtension(LowerExtension(name)) &&
        !listed.count(name)) {
      ThrowInputError(entry.path().string(), 0, "image has no row in " + csv);
    }
  }
  return stream;
}

CameraCalibration ReadSensorYaml(const std::string& path, Pose* T_body_cam) {
  const YAML::Node root = LoadCalibrationYaml(path);
  CameraCalibration c;
  const std::string model = YamlText(root, "camera_model", path, "camera_model");
  if (model != "pinhole") {
    ThrowKeyError(path, "camera_model", "'" + model + "' is not supported (pinhole is)");
  }
  const std::vector<double> k = YamlNumbers(root, "intrinsics", path, "intrinsics", 4);
  c.fx = k[0];
  c.fy = k[1];
  c.cx = k[2];
  c.cy = k[3];
  const std::vector<double> res = YamlNumbers(root, "resolution", path, "resolution", 2);
  c.width = static_cast<int>(res[0]);
  c.height = static_cast<int>(res[1]);
  if (res[0] != c.width || res[1] != c.height) {
    ThrowKeyError(path, "resolution", "expected two whole numbers");
  }
  const std::string distortion = YamlText(root, "distortion_model", path, "distortion_model");
  if (!ParseDistortionModel(distortion, &c.distortion)) {
    ThrowKeyError(path, "distortion_model",
                  "unknown model '" + distortion + "' (radial-tangential, equidistant or none)");
  }
  c.coefficients = YamlNumbers(root, "distortion_coefficients", path, "distortion_coefficients", 0);
  if (c.distortion == DistortionModel::kNone) c.coefficients.clear();
  c.rate_hz = YamlNumber(root, "rate_hz", path, "rate_hz");
  if (!(c.rate_hz > 0.0)) ThrowKeyError(path, "rate_hz", "must be positive");
  *T_body_cam = YamlTransform(root, "T_BS", path, "T_BS");
  c.Validate(path);
  return c;
}

}  // namespace

bool IsEurocLayout(const std::string& dir) {
  std::error_code ec;
  return fs::is_directory(fs::path(dir) / "mav0" / "cam0", ec) ||
         fs::is_regular_file(fs::path(dir) / "cam0" / "sensor.yaml", ec);
}

CameraCalibration ReadEurocSensorYaml(const std::string& path, Pose* T_body_cam) {
  try {
    return ReadSensorYaml(path, T_body_cam);
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, 0, std::string("malformed sensor file: ") + e.what());
  }
}

StereoSequence OpenEurocSequence(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowInputError(dir, 0, "sequence folder does not exist");
  const fs::path mav = MavRoot(dir);
  StereoRig rig;
  Pose T_b_c0 = Pose::Identity(), T_b_c1 = Pose::Identity();
  rig.cam0 = ReadEurocSensorYaml((mav / "cam0" / "sensor.yaml").string(), &T_b_c0);
  rig.cam1 = ReadEurocSensorYaml((mav / "cam1" / "sensor.yaml").string(), &T_b_c1);
  rig.T_cam0_cam1 = T_b_c0.inverse() * T_b_c1;
  rig.T_body_cam0 = T_b_c0;
  const std::string source = (mav / "cam0" / "sensor.yaml").string() + " and cam1/sensor.yaml";
  rig.Validate(source);

  const CameraStream left = ReadCameraCsv(mav / "cam0");
  const CameraStream right = ReadCameraCsv(mav / "cam1");
  std::map<int64_t, size_t> right_at;
  for (size_t i = 0; i < right.times_ns.size(); ++i) right_at[right.times_ns[i]] = i;
  SequenceContents contents;
  contents.dir = dir;
  contents.layout = "euroc";
  contents.has_times = true;
  for (size_t i = 0; i < left.times_ns.size(); ++i) {
    const auto it = right_at.find(left.times_ns[i]);
    if (it == right_at.end()) continue;
    contents.left_paths.push_back(left.paths[i]);
    contents.right_paths.push_back(right.paths[it->second]);
    contents.timestamps_ns.push_back(left.times_ns[i]);
    contents.timestamps.push_back(static_cast<double>(left.times_ns[i]) * 1e-9);
  }
  const size_t pairs = contents.left_paths.size();
  const size_t most = std::max(left.paths.size(), right.paths.size());
  // A camera that dropped a frame now and then loses those pairs; two streams that do not share
  // their timestamps are not one rig.
  if (pairs * 10 < most * 9) {
    ThrowInputError((mav / "cam1" / "data.csv").string(), 0,
                    "only " + std::to_string(pairs) + " of " + std::to_string(most) +
                        " timestamps are in both cameras' data.csv: not a synchronized pair");
  }
  if (pairs < most) {
    std::fprintf(stderr,
                 "warning: %s: %zu timestamps are in one camera's data.csv only; their images "
                 "are skipped\n",
                 mav.string().c_str(), left.paths.size() + right.paths.size() - 2 * pairs);
  }
  contents.calibration_source = source;
  contents.rig = rig;
  return StereoSequence::Open(std::move(contents));
}

}  // namespace stereovo
