#pragma once

#include <string>
#include <utility>
#include <vector>

#include "backend/odometry_options.h"

namespace stereovo {

// The binding of OdometryOptions to YAML configuration files: the one place that knows the
// configuration keys and the option field each one sets (configs/kitti.yaml lists the same keys
// with their defaults). The option structs stay plain, with defaults and Validate().

// Reads a YAML configuration into the options (defaults for absent keys), rejecting unknown
// keys, wrong types and out-of-range values with the file and key in the message. An empty
// path gives the defaults.
OdometryOptions LoadOdometryOptions(const std::string& path);

// OdometryOptions::Validate() with the error of a bad field reported by its configuration key,
// as the loader reports it ("config key 'window.size': must be in [2, 50]"). For options set
// after loading (command-line flags) or built in code.
void ValidateOdometryOptions(const OdometryOptions& options);

// Every configuration key, in reading order, with the value `options` holds for it as a
// configuration file would write it ("features.type" -> "fast_orb", "window.size" -> "8").
std::vector<std::pair<std::string, std::string>> OdometryConfigValues(
    const OdometryOptions& options);

// A configuration file that LoadOdometryOptions() reads back as `options`, every key with its
// value, as nested maps in reading order; `comment` (lines without the leading "# ", wrapped to
// 100 columns) after the %YAML line.
std::string OdometryConfigYaml(const OdometryOptions& options, const std::string& comment);

}  // namespace stereovo
