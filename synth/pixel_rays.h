#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/camera.h"
#include "synth/radtan_camera.h"

namespace stereovo {

// The viewing ray of every pixel of a RadtanCamera, tabulated once for rendering: pixel (u, v)
// sees along (x, y, 1) in the camera frame, (x, y) = camera.Undistort(u, v), so that the
// rendered image is exactly the one the camera's calibration describes.
//
// The renderer's screen-space bins (SceneViewBins) work in a pinhole image. bin_camera() is the
// pinhole camera with the same focal lengths whose pixel grid covers the ideal projections
// (fx x + cx, fy y + cy) of all the rays (wider than the image under barrel distortion); the ray
// of pixel (u, v) passes through pixel (bin_u, bin_v) of it.
class PixelRays {
 public:
  struct Ray {
    double x = 0.0, y = 0.0;  // normalised, undistorted
    // Size of the pixel on the normalised image plane, sqrt(|det d(x, y) / d(u, v)|): the
    // angular footprint the texture filtering uses (1 / f for a pinhole camera).
    double footprint = 0.0;
    int32_t bin_u = 0, bin_v = 0;
  };

  // Throws InputError when the camera is invalid or its distortion cannot be inverted at some
  // pixel (a folded model).
  explicit PixelRays(const RadtanCamera& camera);
  // With the columns bent by a static saddle (RightCameraError::field_rows_px, field_columns_px):
  // pixel (u, v) sees along the ray of column u + rows y^2 - columns x^2, x = (u - cx) / (width /
  // 2), y = (v - cy) / (height / 2). The footprint is the unbent pixel's (the bend changes it by
  // a part in a thousand).
  PixelRays(const RadtanCamera& camera, double field_rows_px, double field_columns_px);
  // The pinhole camera of a StereoCamera, without distortion.
  static RadtanCamera Pinhole(const StereoCamera& camera);

  const RadtanCamera& camera() const { return camera_; }
  const StereoCamera& bin_camera() const { return bin_camera_; }
  const Ray& at(int u, int v) const { return rays_[static_cast<size_t>(v) * camera_.width + u]; }

 private:
  RadtanCamera camera_;
  StereoCamera bin_camera_;
  std::vector<Ray> rays_;
};

}  // namespace stereovo
