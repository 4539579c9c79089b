#pragma once

#include <vector>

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
//  - time_offset_ms: the right image of each frame is taken this long after the left one
//    (before it, when negative), as by two cameras exposed independently whose exposure
//    centres drift apart: it is rendered from where the rig is then along the path (and with
//    the moving objects where they are then), while times.txt, the ground truth and calib.txt
//    stay those of the left camera. Turning at w rad/s, it shifts the right image by about
//    fx * w * offset px: a disparity error, mostly in the turns.
//  - field_rows_px, field_columns_px: the right image's columns bent by a static saddle, as the
//    real KITTI rectifications show (docs/calibration.md, "The disparity field"): right pixel
//    (u, v) sees what the exact camera sees at column u + rows y^2 - columns x^2, with x = (u -
//    cx) / (width / 2) and y = (v - cy) / (height / 2) of the right camera, so a point's measured
//    u_right is that much too small there; the odometry's disparity field reads (rows, columns).
struct RightCameraError {
  double cx_offset_px = 0.0;
  double cy_offset_px = 0.0;
  double rotation_x_deg = 0.0;  // pitch: rows shift
  double rotation_y_deg = 0.0;  // yaw: disparities shift
  double rotation_z_deg = 0.0;  // roll: rows shift across u
  double baseline_error_m = 0.0;
  double time_offset_ms = 0.0;
  double field_rows_px = 0.0;
  double field_columns_px = 0.0;

  bool IsExact() const;
  bool HasField() const { return field_rows_px != 0.0 || field_columns_px != 0.0; }
  // Throws OptionError naming the bad field (|offsets| and |field coefficients| <= 50 px,
  // |angles| <= 5 deg, the rendered baseline positive, |time offset| <= 50 ms).
  void Validate(const StereoCamera& stated) const;
  // The camera the right image is rendered with: the stated one with the principal point moved.
  StereoCamera RenderedIntrinsics(const StereoCamera& stated) const;
  // T_left_right of the rendered right camera: the stated (baseline, 0, 0), plus the baseline
  // error, turned by the rotation (about the right camera's own axes, x then y then z).
  Pose RenderedLeftToRight(const StereoCamera& stated) const;
  // The left camera's pose at the time of frame `frame`'s right image, on the path T_w_c of
  // frames `frame_interval` s apart (frame i at i * frame_interval): between the two frames
  // around that time, rotation by slerp and translation linear in time, and beyond the ends
  // extrapolated from the first or last two frames (a path of one pose: that pose).
  // T_w_c[frame] itself when the right image falls on a frame's time (time_offset_ms 0). Throws
  // InputError for a frame off the path.
  Pose LeftPoseAtRightImage(const std::vector<Pose>& T_w_c, int frame, double frame_interval) const;
};

}  // namespace stereovo
