#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "core/util/enum_names.h"

namespace stereovo {

// Lens distortion of a raw camera, in OpenCV's conventions: radtan is the plumb-bob model
// (k1, k2, p1, p2[, k3]) of cv::undistortPoints, equidistant the fisheye model (k1..k4) of
// cv::fisheye.
enum class DistortionModel { kNone, kRadtan, kEquidistant };
constexpr std::array<EnumName<DistortionModel>, 3> EnumNames(DistortionModel) {
  return {{{DistortionModel::kNone, "none"},
           {DistortionModel::kRadtan, "radtan"},
           {DistortionModel::kEquidistant, "equidistant"}}};
}

// One raw pinhole camera as calibrated (EuRoC sensor.yaml, Kalibr camchain).
struct CameraCalibration {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  DistortionModel distortion = DistortionModel::kNone;
  std::vector<double> coefficients;  // radtan: 4 or 5, equidistant: 4, none: empty
  int width = 0, height = 0;
  double rate_hz = 0.0;  // 0: not stated

  // Throws InputError naming `source` on unusable values.
  void Validate(const std::string& source) const;
};

// Two raw cameras and how they sit: what rectification starts from.
struct StereoRig {
  CameraCalibration cam0;               // left
  CameraCalibration cam1;               // right
  Pose T_cam0_cam1 = Pose::Identity();  // maps cam1 coordinates into cam0's
  std::optional<Pose> T_body_cam0;      // EuRoC's T_BS of cam0, when known

  // Throws InputError naming `source`: either camera unusable, different resolutions or rates,
  // a baseline that is zero or not mostly along x (the rig must be side by side).
  void Validate(const std::string& source) const;
};

// Parses the distortion model names of EuRoC ("radial-tangential", "equidistant") and Kalibr
// ("radtan", "equidistant", "none"); false for anything else.
bool ParseDistortionModel(const std::string& name, DistortionModel* model);

}  // namespace stereovo
