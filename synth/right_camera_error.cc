#include "synth/right_camera_error.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Geometry>

#include "core/util/error.h"

namespace stereovo {
namespace {

constexpr double kMaxOffsetPx = 50.0;
constexpr double kMaxAngleDeg = 5.0;
constexpr double kMaxTimeOffsetMs = 50.0;

void CheckRange(const double& value, double limit, const char* unit) {
  if (!(std::abs(value) <= limit)) {
    char text[96];
    std::snprintf(text, sizeof(text), "must be within [-%g, %g] %s, got %g", limit, limit, unit,
                  value);
    ThrowOptionError(&value, text);
  }
}

}  // namespace

bool RightCameraError::IsExact() const {
  return cx_offset_px == 0.0 && cy_offset_px == 0.0 && rotation_x_deg == 0.0 &&
         rotation_y_deg == 0.0 && rotation_z_deg == 0.0 && baseline_error_m == 0.0 &&
         time_offset_ms == 0.0 && !HasField();
}

void RightCameraError::Validate(const StereoCamera& stated) const {
  CheckRange(cx_offset_px, kMaxOffsetPx, "px");
  CheckRange(cy_offset_px, kMaxOffsetPx, "px");
  CheckRange(rotation_x_deg, kMaxAngleDeg, "deg");
  CheckRange(rotation_y_deg, kMaxAngleDeg, "deg");
  CheckRange(rotation_z_deg, kMaxAngleDeg, "deg");
  CheckRange(time_offset_ms, kMaxTimeOffsetMs, "ms");
  CheckRange(field_rows_px, kMaxOffsetPx, "px");
  CheckRange(field_columns_px, kMaxOffsetPx, "px");
  if (!std::isfinite(baseline_error_m) || !(stated.baseline + baseline_error_m > 0.0) ||
      std::abs(baseline_error_m) > 0.5 * stated.baseline) {
    char text[96];
    std::snprintf(text, sizeof(text), "must be within half the stated baseline (%g m), got %g",
                  0.5 * stated.baseline, baseline_error_m);
    ThrowOptionError(&baseline_error_m, text);
  }
}

StereoCamera RightCameraError::RenderedIntrinsics(const StereoCamera& stated) const {
  StereoCamera c = stated;
  c.cx += cx_offset_px;
  c.cy += cy_offset_px;
  return c;
}

Pose RightCameraError::RenderedLeftToRight(const StereoCamera& stated) const {
  constexpr double kDeg = M_PI / 180.0;
  const Eigen::Matrix3d R = (Eigen::AngleAxisd(rotation_x_deg * kDeg, Eigen::Vector3d::UnitX()) *
                             Eigen::AngleAxisd(rotation_y_deg * kDeg, Eigen::Vector3d::UnitY()) *
                             Eigen::AngleAxisd(rotation_z_deg * kDeg, Eigen::Vector3d::UnitZ()))
                                .toRotationMatrix();
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = Eigen::Vector3d(stated.baseline + baseline_error_m, 0.0, 0.0);
  return T;
}

Pose RightCameraError::LeftPoseAtRightImage(const std::vector<Pose>& T_w_c, int frame,
                                            double frame_interval) const {
  const int n = static_cast<int>(T_w_c.size());
  if (frame < 0 || frame >= n) {
    throw InputError("LeftPoseAtRightImage: frame " + std::to_string(frame) +
                     " is not on the path of " + std::to_string(n) + " poses");
  }
  if (!(frame_interval > 0.0)) {
    throw InputError("LeftPoseAtRightImage: the frame interval must be positive");
  }
  if (time_offset_ms == 0.0 || n == 1) return T_w_c[frame];
  // The right image's time in frames; the two frames around it (the first or last two beyond
  // the ends of the path), and where it falls from the first to the second.
  const double at = frame + 1e-3 * time_offset_ms / frame_interval;
  const int i = std::clamp(static_cast<int>(std::floor(at)), 0, n - 2);
  const double u = at - i;
  if (u == 0.0) return T_w_c[i];
  if (u == 1.0) return T_w_c[i + 1];
  return InterpolatePose(T_w_c[i], T_w_c[i + 1], u);
}

}  // namespace stereovo
