#pragma once

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo {

// How the rendered right camera differs from the calibration written to calib.txt, to test how
// the odometry copes with an imperfect stereo calibration. The left camera is always exact; the
// errors are those of the right camera relative to it.
//  - cx_offset_px: the right images are rendered with principal point cx + this while calib.txt
//    states cx, so every measured disparity comes out this many pixels too small.
//  - cy_offset_px, rotation: vertical offsets between the rows (a rectification residual); a
//    rotation about the y axis also shifts disparities (by about fx * tan(angle) px).
//  - baseline_error_m: rendered baseline = stated + this. It scales every stereo depth, and so
//    the whole trajectory, by the same factor: a pure scale that no image can reveal (only
//    ground truth, or another sensor, can).
struct RightCameraError {
  double cx_offset_px = 0.0;      // synth.right_cx_offset
  double cy_offset_px = 0.0;      // synth.right_cy_offset
  double rotation_x_deg = 0.0;    // synth.right_rotation_x_deg (pitch: rows shift)
  double rotation_y_deg = 0.0;    // synth.right_rotation_y_deg (yaw: disparities shift)
  double rotation_z_deg = 0.0;    // synth.right_rotation_z_deg (roll: rows shift across u)
  double baseline_error_m = 0.0;  // synth.baseline_error_m

  bool IsExact() const;
  // Throws InputError naming the synth.* key of a bad field (|offsets| <= 50 px, |angles| <= 5
  // deg, the rendered baseline positive).
  void Validate(const StereoCamera& stated) const;
  // The camera the right image is rendered with: the stated one with the principal point moved.
  StereoCamera RenderedIntrinsics(const StereoCamera& stated) const;
  // T_left_right of the rendered right camera: the stated (baseline, 0, 0), plus the baseline
  // error, turned by the rotation (about the right camera's own axes, x then y then z).
  Pose RenderedLeftToRight(const StereoCamera& stated) const;
};

}  // namespace stereovo
