#pragma once

#include <array>

#include "core/geometry/se3.h"
#include "core/util/enum_names.h"
#include "synth/radtan_camera.h"

namespace stereovo {

// Lens distortion of a synthetic EuRoC-layout sequence: the rig's radial-tangential
// coefficients, or none (pinhole cameras, zeros written in the same model).
enum class SyntheticDistortion { kRadtan, kNone };
constexpr std::array<EnumName<SyntheticDistortion>, 2> EnumNames(SyntheticDistortion) {
  return {{{SyntheticDistortion::kRadtan, "radtan"}, {SyntheticDistortion::kNone, "none"}}};
}

// Two raw cameras on a body, as EuRoC's sensor.yaml files describe them: T_body_cam is T_BS
// (maps camera coordinates into the body frame). The cameras are not rectified: they differ in
// intrinsics and distortion, and cam1 is turned slightly against cam0.
struct SyntheticRig {
  RadtanCamera cam0, cam1;
  Pose T_body_cam0 = Pose::Identity();
  Pose T_body_cam1 = Pose::Identity();
  double rate_hz = 20.0;

  // The calibration of EuRoC's VI-Sensor as published with V1_01_easy (cam0 and cam1
  // sensor.yaml): 752x480, fu ~458 px, radtan k1 ~ -0.28, k2 ~ 0.07, p1, p2 ~ 1e-4; T_BS with
  // their rotations made exactly orthonormal: a 0.110 m baseline, cam1 turned 0.82 deg against
  // cam0 (mostly about the x axis, so rows are offset by several pixels), both looking along
  // the body's z axis.
  static SyntheticRig EurocLike();
  SyntheticRig WithDistortion(SyntheticDistortion distortion) const;

  Pose T_cam0_cam1() const { return T_body_cam0.inverse() * T_body_cam1; }
  double baseline() const { return T_cam0_cam1().translation().norm(); }
  // Throws InputError naming the camera.
  void Validate() const;
};

}  // namespace stereovo
