#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/cost_functions.h"

namespace stereovo {

// A landmark anchored in its host keyframe's left image: (u, v, ρ), its pixel and its disparity
// in the measured (uncorrected) disparity space. With the right camera's disparity offset δ its
// host-camera point is z = fx*b / (ρ - δ), x = (u - cx) z / fx, y = (v - cy) z / fy, so a change
// of δ moves every anchored landmark's depth with it: the offset and the depths it implies are
// one direction of the parameter space, straight in these coordinates, where a world point
// (x, y, z) has to follow a hyperbola that Gauss-Newton takes many iterations to walk.

// The smallest ρ - δ (px) at which an anchored landmark has a finite, positive depth.
inline constexpr double kMinHostDisparity = 1e-6;

template <typename T>
bool HostPointFromDisparity(const StereoIntrinsics& k, const T* uvr, const T& offset,
                            Eigen::Matrix<T, 3, 1>* p_h) {
  const T d = uvr[2] - offset;
  if (!(d > T(kMinHostDisparity))) return false;
  const T z = T(k.fx_b) / d;
  *p_h << (uvr[0] - T(k.cx)) * z / T(k.fx), (uvr[1] - T(k.cy)) * z / T(k.fy), z;
  return true;
}

// The host's own stereo observation: residual = (u_l - u, v - v, u_r - (u - ρ)) / sigma (the
// offset cancels: the measured u_r + δ against u - (ρ - δ)). Parameter: (u, v, ρ). Linear.
class HostStereoObservationError final : public ceres::SizedCostFunction<3, 3> {
 public:
  HostStereoObservationError(const Eigen::Vector3d& uvu, double sigma_px)
      : uvu_(uvu), inv_sigma_(1.0 / sigma_px) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d uvu_;
  double inv_sigma_;
};

// Another keyframe's observation of an anchored landmark (stereo, or monocular with the third
// residual 0 as in MonoReprojectionError), residual = (u_l - û_l, v - v̂, u_r + δ - û_r) / sigma.
// Evaluated in homogeneous form, with the host ray m = ((u - cx) / fx, (v - cy) / fy, 1) and the
// inverse depth w = (ρ - δ) / (fx b): h = w p_c = R_c R_h^T m + w (t_c - R_c R_h^T t_h), û =
// fx h_x / h_z + cx, û_r = û - (ρ - δ) / h_z. It stays defined at and beyond infinite depth (w <=
// 0), where a trial step of the shared δ takes the farthest points, so such a step is evaluated
// and judged instead of rejected for every landmark at once. Parameters: host q (4), t (3),
// observing q (4), t (3), (u, v, ρ) (3), (δ, pad, pad) (3).
struct HostedObservationFunctor {
  StereoIntrinsics k;
  Eigen::Vector3d uvu;
  double sigma_px = 1.0;
  bool stereo = true;

  template <typename T>
  bool operator()(const T* q_h, const T* t_h, const T* q_c, const T* t_c, const T* uvr,
                  const T* offset, T* residuals) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    const Vec3 m((uvr[0] - T(k.cx)) / T(k.fx), (uvr[1] - T(k.cy)) / T(k.fy), T(1.0));
    const T disparity = uvr[2] - offset[0];
    const T w = disparity / T(k.fx_b);
    const Eigen::Map<const Eigen::Quaternion<T>> R_h(q_h);
    const Eigen::Map<const Eigen::Quaternion<T>> R_c(q_c);
    const Vec3 h = R_c * (R_h.conjugate() * (m - w * Eigen::Map<const Vec3>(t_h))) +
                   w * Eigen::Map<const Vec3>(t_c);
    // In front of the camera: p_c.z = h_z / w > kMinProjectionDepth for a finite point.
    if (!(h.z() > T(1e-9)) || !(h.z() > T(kMinProjectionDepth) * w)) return false;
    const T u = T(k.fx) * h.x() / h.z() + T(k.cx);
    const T v = T(k.fy) * h.y() / h.z() + T(k.cy);
    residuals[0] = (T(uvu.x()) - u) / T(sigma_px);
    residuals[1] = (T(uvu.y()) - v) / T(sigma_px);
    if (stereo) {
      residuals[2] = (T(uvu.z()) + offset[0] - (u - disparity / h.z())) / T(sigma_px);
    } else {
      residuals[2] = T(0.0);
    }
    return true;
  }
};

// The ceres cost function of a HostedObservationFunctor (automatic derivatives).
ceres::CostFunction* NewHostedObservationError(const StereoIntrinsics& k,
                                               const Eigen::Vector3d& uvu, double sigma_px,
                                               bool stereo);

}  // namespace stereovo
