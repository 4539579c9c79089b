#include "core/geometry/camera.h"

#include <cmath>
#include <sstream>

#include "core/util/error.h"

namespace stereovo {

void StereoCamera::Validate(const std::string& source) const {
  auto fail = [&](const std::string& what) { ThrowInputError(source, 0, what); };
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    fail("focal length must be positive (fx = " + std::to_string(fx) +
         ", fy = " + std::to_string(fy) + ")");
  }
  if (!(baseline > 0.0) || !std::isfinite(baseline)) {
    fail("stereo baseline must be positive (P1[0,3] must be negative); got baseline " +
         std::to_string(baseline) + " m");
  }
  if (!std::isfinite(cx) || !std::isfinite(cy)) fail("principal point is not finite");
  if (!std::isfinite(right_cx_offset) || std::abs(right_cx_offset) > 0.5 * fx) {
    fail("the right camera's principal point (P1[0][2]) differs from the left one's by " +
         std::to_string(right_cx_offset) + " px: not a rectified pair");
  }
  if (width > 0 && height > 0 && (cx < 0.0 || cy < 0.0 || cx >= width || cy >= height)) {
    std::ostringstream msg;
    msg << "principal point (" << cx << ", " << cy << ") lies outside the " << width << "x"
        << height << " image";
    fail(msg.str());
  }
}

Eigen::Vector2d StereoCamera::Project(const Eigen::Vector3d& p) const {
  return {fx * p.x() / p.z() + cx, fy * p.y() / p.z() + cy};
}

Eigen::Vector3d StereoCamera::ProjectStereo(const Eigen::Vector3d& p) const {
  const double inv_z = 1.0 / p.z();
  const double u = fx * p.x() * inv_z + cx;
  return {u, fy * p.y() * inv_z + cy, u - fx * baseline * inv_z};
}

Eigen::Vector3d StereoCamera::BackProject(double u, double v, double depth) const {
  return {(u - cx) / fx * depth, (v - cy) / fy * depth, depth};
}

}  // namespace stereovo
