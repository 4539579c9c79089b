#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "backend/cost_functions.h"

namespace stereovo {

// Templated reference versions of the analytic cost functions in cost_functions.h, for
// ceres::AutoDiffCostFunction. They are deliberately written differently (Eigen quaternion
// algebra instead of the expanded rotation formula) so the Jacobian tests compare two independent
// derivations. The analytic versions are faster; use these only as a reference or a fallback.

struct StereoReprojectionFunctor {
  StereoIntrinsics k;
  Eigen::Vector3d uvu;
  double sigma_px = 1.0;

  template <typename T>
  bool operator()(const T* q, const T* t, const T* p, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(q);
    const Eigen::Matrix<T, 3, 1> p_c = rotation * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p) +
                                       Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    if (!(p_c.z() > T(kMinProjectionDepth))) return false;
    const T u = T(k.fx) * p_c.x() / p_c.z() + T(k.cx);
    const T v = T(k.fy) * p_c.y() / p_c.z() + T(k.cy);
    const T u_r = u - T(k.fx_b) / p_c.z();
    residuals[0] = (T(uvu.x()) - u) / T(sigma_px);
    residuals[1] = (T(uvu.y()) - v) / T(sigma_px);
    residuals[2] = (T(uvu.z()) - u_r) / T(sigma_px);
    return true;
  }
};

struct StereoReprojectionOffsetFunctor {
  StereoIntrinsics k;
  Eigen::Vector3d uvu;
  double sigma_px = 1.0;
  double flow_px_per_ms = 0.0;

  template <typename T>
  bool operator()(const T* q, const T* t, const T* p, const T* offset, T* residuals) const {
    const StereoReprojectionFunctor plain{k, uvu, sigma_px};
    if (!plain(q, t, p, residuals)) return false;
    // the measured u_r + offset - flow * time offset; offset[2]: padding
    residuals[2] += (offset[0] - T(flow_px_per_ms) * offset[1]) / T(sigma_px);
    return true;
  }
};

struct MonoReprojectionFunctor {
  StereoIntrinsics k;
  Eigen::Vector2d uv;
  double sigma_px = 1.0;

  template <typename T>
  bool operator()(const T* q, const T* t, const T* p, T* residuals) const {
    const StereoReprojectionFunctor stereo{k, Eigen::Vector3d(uv.x(), uv.y(), 0.0), sigma_px};
    if (!stereo(q, t, p, residuals)) return false;
    residuals[2] = T(0.0);  // padding, see MonoReprojectionError
    return true;
  }
};

struct StereoAlignmentFunctor {
  Eigen::Vector3d p_c_measured;
  Eigen::Matrix3d sqrt_information;
  double weight = 1.0;

  template <typename T>
  bool operator()(const T* q, const T* t, const T* p, T* residuals) const {
    const Eigen::Map<const Eigen::Quaternion<T>> rotation(q);
    const Eigen::Matrix<T, 3, 1> p_c = rotation * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(p) +
                                       Eigen::Map<const Eigen::Matrix<T, 3, 1>>(t);
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residuals);
    r = T(weight) * sqrt_information.cast<T>() * (p_c - p_c_measured.cast<T>());
    return true;
  }
};

}  // namespace stereovo
