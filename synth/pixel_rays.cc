#include "synth/pixel_rays.h"

#include <algorithm>
#include <cmath>
#include <string>

#include <Eigen/LU>

#include "core/geometry/disparity_field.h"
#include "core/util/error.h"

namespace stereovo {

PixelRays::PixelRays(const RadtanCamera& camera) : PixelRays(camera, 0.0, 0.0) {}

RadtanCamera PixelRays::Pinhole(const StereoCamera& camera) {
  RadtanCamera r;
  r.fx = camera.fx;
  r.fy = camera.fy;
  r.cx = camera.cx;
  r.cy = camera.cy;
  r.width = camera.width;
  r.height = camera.height;
  return r;
}

PixelRays::PixelRays(const RadtanCamera& camera, double field_rows_px, double field_columns_px)
    : camera_(camera) {
  camera.Validate("synthetic camera");
  const int w = camera.width, h = camera.height;
  rays_.resize(static_cast<size_t>(w) * h);
  double u_lo = HUGE_VAL, u_hi = -HUGE_VAL, v_lo = HUGE_VAL, v_hi = -HUGE_VAL;
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      Eigen::Vector2d xy;
      Eigen::Matrix2d J;
      const bool inverted = camera.Undistort(u, v, &xy);
      if (inverted) camera.Distort(xy, &J);
      if (!inverted || !(J.determinant() > 0.0)) {
        ThrowInputError("synthetic camera", 0,
                        "the distortion cannot be inverted at pixel (" + std::to_string(u) + ", " +
                            std::to_string(v) + ")");
      }
      Ray& r = rays_[static_cast<size_t>(v) * w + u];
      r.x = xy.x();
      r.y = xy.y();
      if (field_rows_px != 0.0 || field_columns_px != 0.0) {
        // The right pixel's own position in the field (the renderer's model of the cause).
        const Eigen::Vector2d basis = DisparityFieldBasis(camera.cx, camera.cy, w, h, u, v);
        r.x += (field_rows_px * basis.x() + field_columns_px * basis.y()) / camera.fx;
      }
      r.footprint = 1.0 / std::sqrt(J.determinant() * camera.fx * camera.fy);
      const double iu = camera.fx * r.x + camera.cx, iv = camera.fy * r.y + camera.cy;
      u_lo = std::min(u_lo, iu);
      u_hi = std::max(u_hi, iu);
      v_lo = std::min(v_lo, iv);
      v_hi = std::max(v_hi, iv);
    }
  }
  // Two pixels of room on every side of the ideal projections.
  const double du = 2.0 - std::floor(u_lo), dv = 2.0 - std::floor(v_lo);
  bin_camera_.fx = camera.fx;
  bin_camera_.fy = camera.fy;
  bin_camera_.cx = camera.cx + du;
  bin_camera_.cy = camera.cy + dv;
  bin_camera_.baseline = 1.0;  // unused
  bin_camera_.width = static_cast<int>(std::floor(u_hi + du)) + 3;
  bin_camera_.height = static_cast<int>(std::floor(v_hi + dv)) + 3;
  if (bin_camera_.width > 65536 || bin_camera_.height > 65536) {
    ThrowInputError("synthetic camera", 0, "the distortion spreads the rays too wide to render");
  }
  for (Ray& r : rays_) {
    r.bin_u = static_cast<int32_t>(bin_camera_.fx * r.x + bin_camera_.cx);
    r.bin_v = static_cast<int32_t>(bin_camera_.fy * r.y + bin_camera_.cy);
  }
}

}  // namespace stereovo
