#pragma once

#include <Eigen/Core>

#include "core/geometry/camera.h"

namespace stereovo {

// The basis of the disparity field (DisparityOffsetTerm::field_rows_px, field_columns_px) at the
// left-image pixel (u, v): (y^2, -x^2), with x = (u - cx) / (width / 2) and y = (v - cy) /
// (height / 2); zero when the camera's image size is unknown.
inline Eigen::Vector2d DisparityFieldBasis(const StereoCamera& camera, double u, double v) {
  if (camera.width <= 0 || camera.height <= 0) return Eigen::Vector2d::Zero();
  const double x = (u - camera.cx) / (0.5 * camera.width);
  const double y = (v - camera.cy) / (0.5 * camera.height);
  return {y * y, -x * x};
}

// The field's correction of u_right at (u, v), px.
inline double DisparityFieldAt(const StereoCamera& camera, double rows_px, double columns_px,
                               double u, double v) {
  const Eigen::Vector2d basis = DisparityFieldBasis(camera, u, v);
  return rows_px * basis.x() + columns_px * basis.y();
}

}  // namespace stereovo
