#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "core/geometry/camera.h"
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

// A rectification a dataset publishes with its raw images (KITTI raw: R_rect_xx and P_rect_xx
// of each camera, into images of S_rect_xx): x_rect = R x_raw, then P projects.
struct PublishedRectification {
  Eigen::Matrix3d R_left = Eigen::Matrix3d::Identity(), R_right = Eigen::Matrix3d::Identity();
  Eigen::Matrix<double, 3, 4> P_left = Eigen::Matrix<double, 3, 4>::Zero();
  Eigen::Matrix<double, 3, 4> P_right = Eigen::Matrix<double, 3, 4>::Zero();
  int width = 0, height = 0;
};

// Two raw cameras and how they sit: what rectification starts from.
struct StereoRig {
  CameraCalibration cam0;               // left
  CameraCalibration cam1;               // right
  Pose T_cam0_cam1 = Pose::Identity();  // maps cam1 coordinates into cam0's
  std::optional<Pose> T_body_cam0;      // EuRoC's T_BS of cam0, when known
  // Used as it is instead of one computed by cv::stereoRectify, so that the rectified images
  // are the dataset's own; the poses are then of the rectified left camera.
  std::optional<PublishedRectification> rectification;

  // Throws InputError naming `source`: either camera unusable, different resolutions or rates,
  // a baseline that is zero or not mostly along x (the rig must be side by side).
  void Validate(const std::string& source) const;
};

// The rectified pair's camera a published rectification states: fx, fy, cx, cy of P_left, the
// baseline from the two P's fourth columns, right_cx_offset from their principal points, its
// size. Throws InputError naming `source` unless the right camera sits to the left one's right.
StereoCamera PublishedCamera(const PublishedRectification& rectification,
                             const std::string& source);

// Maps the published rectified left camera's coordinates into those of the rectification's
// reference camera (KITTI: the rectified camera 00), whose frame P_left = K [I | t] is offset
// from by t: a translation by -t (the identity for camera 00 itself).
Pose PublishedLeftToFirst(const PublishedRectification& rectification);

// Parses the distortion model names of EuRoC ("radial-tangential", "equidistant") and Kalibr
// ("radtan", "equidistant", "none"); false for anything else.
bool ParseDistortionModel(const std::string& name, DistortionModel* model);

}  // namespace stereovo
