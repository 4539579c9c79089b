#pragma once

#include <Eigen/Core>

#include "core/geometry/camera.h"

namespace stereovo {

// The basis of the disparity field (DisparityOffsetTerm::field_rows_px, field_columns_px) at the
// pixel (u, v) of an image of width x height with principal point (cx, cy): (y^2, -x^2), with
// x = (u - cx) / (width / 2) and y = (v - cy) / (height / 2); zero when the size is unknown.
inline Eigen::Vector2d DisparityFieldBasis(double cx, double cy, int width, int height, double u,
                                           double v) {
  if (width <= 0 || height <= 0) return Eigen::Vector2d::Zero();
  const double x = (u - cx) / (0.5 * width);
  const double y = (v - cy) / (0.5 * height);
  return {y * y, -x * x};
}

// The same at the left-image pixel (u, v) of the rig.
inline Eigen::Vector2d DisparityFieldBasis(const StereoCamera& camera, double u, double v) {
  return DisparityFieldBasis(camera.cx, camera.cy, camera.width, camera.height, u, v);
}

// The field's correction of u_right at (u, v), px.
inline double DisparityFieldAt(const StereoCamera& camera, double rows_px, double columns_px,
                               double u, double v) {
  const Eigen::Vector2d basis = DisparityFieldBasis(camera, u, v);
  return rows_px * basis.x() + columns_px * basis.y();
}

}  // namespace stereovo
