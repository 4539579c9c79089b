#include "synth/radtan_camera.h"

#include <cmath>
#include <string>

#include <Eigen/LU>

#include "core/util/error.h"

namespace stereovo {

Eigen::Vector2d RadtanCamera::Distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* jacobian) const {
  const double x = xy.x(), y = xy.y();
  const double x2 = x * x, y2 = y * y, xy2 = 2.0 * x * y, r2 = x2 + y2;
  const double radial = 1.0 + r2 * (k1 + r2 * k2);
  const Eigen::Vector2d d(x * radial + p1 * xy2 + p2 * (r2 + 2.0 * x2),
                          y * radial + p1 * (r2 + 2.0 * y2) + p2 * xy2);
  if (jacobian != nullptr) {
    // d(radial) / dx = 2 x (k1 + 2 k2 r^2), likewise for y.
    const double dradial = 2.0 * (k1 + 2.0 * k2 * r2);
    (*jacobian)(0, 0) = radial + x2 * dradial + 2.0 * p1 * y + 6.0 * p2 * x;
    (*jacobian)(0, 1) = x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    (*jacobian)(1, 0) = x * y * dradial + 2.0 * p1 * x + 2.0 * p2 * y;
    (*jacobian)(1, 1) = radial + y2 * dradial + 6.0 * p1 * y + 2.0 * p2 * x;
  }
  return d;
}

Eigen::Vector2d RadtanCamera::Project(const Eigen::Vector3d& p) const {
  const Eigen::Vector2d d = Distort({p.x() / p.z(), p.y() / p.z()});
  return {fx * d.x() + cx, fy * d.y() + cy};
}

bool RadtanCamera::Undistort(double u, double v, Eigen::Vector2d* xy) const {
  const Eigen::Vector2d target((u - cx) / fx, (v - cy) / fy);
  if (!HasDistortion()) {
    *xy = target;
    return true;
  }
  Eigen::Vector2d p = target;
  Eigen::Matrix2d J;
  double last_step = HUGE_VAL;
  for (int iteration = 0; iteration < 60; ++iteration) {
    const Eigen::Vector2d residual = Distort(p, &J) - target;
    const double det = J.determinant();
    if (!(det > 0.0)) return false;  // folded: the distortion is not invertible here
    const Eigen::Vector2d step = J.inverse() * residual;
    const double size = step.lpNorm<Eigen::Infinity>();
    // Newton converges quadratically; stop once the steps stop shrinking (rounding level).
    if (!(size < last_step) || size == 0.0) break;
    p -= step;
    last_step = size;
  }
  const Eigen::Vector2d error = Distort(p) - target;
  // Within 1e-9 pixels of (u, v).
  if (!(std::abs(error.x()) * fx < 1e-9 && std::abs(error.y()) * fy < 1e-9)) return false;
  *xy = p;
  return true;
}

RadtanCamera RadtanCamera::WithoutDistortion() const {
  RadtanCamera c = *this;
  c.k1 = c.k2 = c.p1 = c.p2 = 0.0;
  return c;
}

void RadtanCamera::Validate(const std::string& source) const {
  auto fail = [&](const std::string& what) { ThrowInputError(source, 0, what); };
  if (!(fx > 0.0) || !(fy > 0.0) || !std::isfinite(fx) || !std::isfinite(fy)) {
    fail("focal length must be positive (fx = " + std::to_string(fx) +
         ", fy = " + std::to_string(fy) + ")");
  }
  if (width < 16 || height < 16 || width > 16384 || height > 16384) {
    fail("image size must be within [16, 16384], got " + std::to_string(width) + "x" +
         std::to_string(height));
  }
  if (!(cx >= 0.0 && cx < width && cy >= 0.0 && cy < height)) {
    fail("principal point (" + std::to_string(cx) + ", " + std::to_string(cy) +
         ") lies outside the image");
  }
  for (const double k : {k1, k2, p1, p2}) {
    if (!std::isfinite(k)) fail("distortion coefficients must be finite");
  }
}

}  // namespace stereovo
