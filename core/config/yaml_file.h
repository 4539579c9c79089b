#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// Opens a YAML file (a configuration) with cv::FileStorage. The parser insists on the
// "%YAML:1.0" directive of OpenCV's own files: plain YAML files get it prepended. (Calibration
// files are read with yaml-cpp: core/io/calibration_yaml.h.) Returns false for a file that holds
// nothing but the directive and comments. Throws InputError naming the file when it is missing,
// unreadable or not valid YAML.
bool OpenYamlFile(const std::string& path, cv::FileStorage* storage);

}  // namespace stereovo
