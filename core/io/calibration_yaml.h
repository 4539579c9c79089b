#pragma once

#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/geometry/se3.h"

namespace stereovo {

// Calibration files (EuRoC's sensor.yaml, Kalibr's camchain.yaml), read with yaml-cpp. Each
// typed read throws InputError "FILE: key 'KEY': ..." naming the file and the key (a dotted path
// for nested maps) when the key is missing or malformed.

// Loads `path`. OpenCV's "%YAML:1.0" first line (EuRoC's files start with it; it is not a YAML
// directive) is dropped. Throws InputError naming the file (and line) when it is missing or not
// valid YAML, or not a map.
YAML::Node LoadCalibrationYaml(const std::string& path);

[[noreturn]] void ThrowKeyError(const std::string& path, const std::string& key,
                                const std::string& message);
// True when map[name] is there and not null.
bool HasKey(const YAML::Node& map, const std::string& name);
std::string YamlText(const YAML::Node& map, const std::string& name, const std::string& path,
                     const std::string& key);
double YamlNumber(const YAML::Node& map, const std::string& name, const std::string& path,
                  const std::string& key);
// A flat list of numbers; `count` 0 accepts any length.
std::vector<double> YamlNumbers(const YAML::Node& map, const std::string& name,
                                const std::string& path, const std::string& key, size_t count);
// A rigid 4x4 transform: OpenCV's {rows: 4, cols: 4, data: [16 numbers]} (EuRoC) or a list of
// four rows of four numbers (Kalibr). The last row must be 0 0 0 1 and the rotation orthonormal
// to 1e-3; it is re-orthonormalized (the files print 9-12 digits).
Pose YamlTransform(const YAML::Node& map, const std::string& name, const std::string& path,
                   const std::string& key);

}  // namespace stereovo
