#include "core/io/yaml_file.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <Eigen/SVD>

#include "core/util/error.h"

namespace stereovo {

bool OpenYamlFile(const std::string& path, cv::FileStorage* storage) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError(path, 0, "file is missing");
  std::ifstream in(path);
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (!in.good() && !in.eof()) ThrowInputError(path, 0, "cannot read file");
  std::string text = buffer.str();
  if (text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
  // Only the directive (and blank lines): nothing to parse.
  if (text.find_first_not_of(" \t\r\n", text.find('\n')) == std::string::npos) return false;
  try {
    if (!storage->open(
            text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML)) {
      ThrowInputError(path, 0, "cannot read file");
    }
  } catch (const cv::Exception& e) {
    ThrowInputError(path, 0, "not valid YAML: " + e.err);
  } catch (const std::exception& e) {
    // The parser also lets other exceptions through, e.g. std::length_error for an empty key
    // ("  : value"), found by tests/fuzz/config_fuzzer.
    ThrowInputError(path, 0, std::string("not valid YAML (") + e.what() + ")");
  }
  return true;
}

}  // namespace stereovo

namespace stereovo {

namespace {

[[noreturn]] void FailKey(const std::string& path, const std::string& key,
                          const std::string& message) {
  ThrowInputError(path, 0, "key '" + key + "': " + message);
}

cv::FileNode Child(const cv::FileNode& map, const std::string& name, const std::string& path,
                   const std::string& key) {
  if (!map.isMap()) FailKey(path, key, "missing (the enclosing node is not a map)");
  const cv::FileNode node = map[name];
  if (node.empty() || node.isNone()) FailKey(path, key, "missing");
  return node;
}

double NodeNumber(const cv::FileNode& node, const std::string& path, const std::string& key) {
  if (!node.isInt() && !node.isReal()) FailKey(path, key, "expected numbers");
  const double v =
      node.isInt() ? static_cast<double>(static_cast<int>(node)) : static_cast<double>(node);
  if (!std::isfinite(v)) FailKey(path, key, "expected finite numbers");
  return v;
}

}  // namespace

std::string YamlText(const cv::FileNode& map, const std::string& name, const std::string& path,
                     const std::string& key) {
  const cv::FileNode node = Child(map, name, path, key);
  if (!node.isString()) FailKey(path, key, "expected a word");
  std::string value = static_cast<std::string>(node);
  // cv::FileStorage keeps a trailing "# comment" in plain scalars.
  const size_t hash = value.find(" #");
  if (hash != std::string::npos) value.erase(hash);
  value.erase(value.find_last_not_of(" \t") + 1);
  return value;
}

double YamlNumber(const cv::FileNode& map, const std::string& name, const std::string& path,
                  const std::string& key) {
  return NodeNumber(Child(map, name, path, key), path, key);
}

std::vector<double> YamlNumbers(const cv::FileNode& map, const std::string& name,
                                const std::string& path, const std::string& key, size_t count) {
  const cv::FileNode node = Child(map, name, path, key);
  if (!node.isSeq()) FailKey(path, key, "expected a list of numbers");
  std::vector<double> values;
  for (const cv::FileNode& item : node) values.push_back(NodeNumber(item, path, key));
  if (count != 0 && values.size() != count) {
    FailKey(path, key,
            "expected " + std::to_string(count) + " numbers, got " + std::to_string(values.size()));
  }
  return values;
}

Eigen::Isometry3d YamlTransform(const cv::FileNode& map, const std::string& name,
                                const std::string& path, const std::string& key) {
  const cv::FileNode node = Child(map, name, path, key);
  std::vector<double> m;
  if (node.isMap()) {
    const double rows = YamlNumber(node, "rows", path, key + ".rows");
    const double cols = YamlNumber(node, "cols", path, key + ".cols");
    if (rows != 4 || cols != 4) FailKey(path, key, "expected a 4x4 matrix");
    m = YamlNumbers(node, "data", path, key + ".data", 16);
  } else if (node.isSeq()) {
    for (const cv::FileNode& row : node) {
      if (!row.isSeq() || row.size() != 4) FailKey(path, key, "expected four rows of four numbers");
      for (const cv::FileNode& item : row) m.push_back(NodeNumber(item, path, key));
    }
    if (m.size() != 16) FailKey(path, key, "expected four rows of four numbers");
  } else {
    FailKey(path, key, "expected a 4x4 matrix");
  }
  Eigen::Matrix4d T;
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) T(r, c) = m[static_cast<size_t>(4 * r + c)];
  }
  if (T.row(3) != Eigen::RowVector4d(0, 0, 0, 1)) FailKey(path, key, "last row must be 0 0 0 1");
  const Eigen::Matrix3d R = T.topLeftCorner<3, 3>();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-3 || R.determinant() <= 0.0) {
    FailKey(path, key, "the rotation part is not a rotation");
  }
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  // Re-orthonormalized (SVD): calibration files print 9-12 digits.
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(R, Eigen::ComputeFullU | Eigen::ComputeFullV);
  out.linear() = svd.matrixU() * svd.matrixV().transpose();
  out.translation() = T.topRightCorner<3, 1>();
  return out;
}

}  // namespace stereovo
