#include "core/io/calibration_yaml.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/config/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

YAML::Node Child(const YAML::Node& map, const std::string& name, const std::string& path,
                 const std::string& key) {
  if (!map.IsMap()) ThrowKeyError(path, key, "missing (the enclosing node is not a map)");
  const YAML::Node node = map[name];
  if (!node.IsDefined() || node.IsNull()) ThrowKeyError(path, key, "missing");
  return node;
}

double NodeNumber(const YAML::Node& node, const std::string& path, const std::string& key) {
  double v = 0.0;
  if (!node.IsScalar() || !YAML::convert<double>::decode(node, v) || !std::isfinite(v)) {
    ThrowKeyError(path, key, "expected finite numbers");
  }
  return v;
}

}  // namespace

YAML::Node LoadCalibrationYaml(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError(path, 0, "file is missing");
  std::string text = ReadFileText(path);
  if (text.rfind("%YAML:", 0) == 0) {
    // Emptied, not removed: the parser's line numbers stay those of the file.
    text.replace(0, std::min(text.find('\n'), text.size()), "");
  }
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    ThrowInputError(path, e.mark.line >= 0 ? e.mark.line + 1 : 0, "not valid YAML: " + e.msg);
  }
  if (!root.IsMap()) ThrowInputError(path, 0, "not a calibration file (expected a map of keys)");
  return root;
}

void ThrowKeyError(const std::string& path, const std::string& key, const std::string& message) {
  ThrowInputError(path, 0, "key '" + key + "': " + message);
}

bool HasKey(const YAML::Node& map, const std::string& name) {
  return map.IsMap() && map[name].IsDefined() && !map[name].IsNull();
}

std::string YamlText(const YAML::Node& map, const std::string& name, const std::string& path,
                     const std::string& key) {
  const YAML::Node node = Child(map, name, path, key);
  if (!node.IsScalar()) ThrowKeyError(path, key, "expected a word");
  return node.Scalar();
}

double YamlNumber(const YAML::Node& map, const std::string& name, const std::string& path,
                  const std::string& key) {
  return NodeNumber(Child(map, name, path, key), path, key);
}

std::vector<double> YamlNumbers(const YAML::Node& map, const std::string& name,
                                const std::string& path, const std::string& key, size_t count) {
  const YAML::Node node = Child(map, name, path, key);
  if (!node.IsSequence()) ThrowKeyError(path, key, "expected a list of numbers");
  std::vector<double> values;
  for (const YAML::Node& item : node) values.push_back(NodeNumber(item, path, key));
  if (count != 0 && values.size() != count) {
    ThrowKeyError(
        path, key,
        "expected " + std::to_string(count) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

Pose YamlTransform(const YAML::Node& map, const std::string& name, const std::string& path,
                   const std::string& key) {
  const YAML::Node node = Child(map, name, path, key);
  std::vector<double> m;
  if (node.IsMap()) {
    const double rows = YamlNumber(node, "rows", path, key + ".rows");
    const double cols = YamlNumber(node, "cols", path, key + ".cols");
    if (rows != 4 || cols != 4) ThrowKeyError(path, key, "expected a 4x4 matrix");
    m = YamlNumbers(node, "data", path, key + ".data", 16);
  } else if (node.IsSequence() && node.size() == 4) {
    for (const YAML::Node& row : node) {
      if (!row.IsSequence() || row.size() != 4) {
        ThrowKeyError(path, key, "expected four rows of four numbers");
      }
      for (const YAML::Node& item : row) m.push_back(NodeNumber(item, path, key));
    }
  } else {
    ThrowKeyError(path, key, "expected a 4x4 matrix");
  }
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = m[static_cast<size_t>(4 * r + c)];
  }
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1))
    ThrowKeyError(path, key, "last row must be 0 0 0 1");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() <= 0.0) {
    ThrowKeyError(path, key, "the rotation part is not a rotation");
  }
  Pose out = Pose::Identity();
  out.linear() = NearestRotation(R);
  out.translation() = T.topRightCorner<3, 1>();
  return out;
}

}  // namespace stereovo
