#pragma once

#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>

namespace stereovo {

// Opens a YAML file with cv::FileStorage. The parser insists on the "%YAML:1.0" directive of
// OpenCV's own files (EuRoC's sensor.yaml has it): plain YAML files (Kalibr's camchain.yaml,
// hand-written configurations) get it prepended. Returns false for a file that holds nothing
// but the directive and comments. Throws InputError naming the file when it is missing,
// unreadable or not valid YAML.
bool OpenYamlFile(const std::string& path, cv::FileStorage* storage);

// Typed reads of one key of a YAML map, for calibration files (sensor.yaml, camchain.yaml).
// Each throws InputError "FILE: key 'KEY': ..." when the key is missing or malformed; `key` is
// the name shown (a dotted path for nested maps).
std::string YamlText(const cv::FileNode& map, const std::string& name, const std::string& path,
                     const std::string& key);
double YamlNumber(const cv::FileNode& map, const std::string& name, const std::string& path,
                  const std::string& key);
// A flat list of numbers; `count` 0 accepts any length.
std::vector<double> YamlNumbers(const cv::FileNode& map, const std::string& name,
                                const std::string& path, const std::string& key, size_t count);
// A rigid 4x4 transform: OpenCV's {rows: 4, cols: 4, data: [16 numbers]} (EuRoC) or a list of
// four rows of four numbers (Kalibr). The last row must be 0 0 0 1 and the rotation orthonormal
// to 1e-3 (it is re-orthonormalized).
Eigen::Isometry3d YamlTransform(const cv::FileNode& map, const std::string& name,
                                const std::string& path, const std::string& key);

}  // namespace stereovo
