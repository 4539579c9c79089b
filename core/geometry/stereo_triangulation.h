#pragma once

#include <Eigen/Core>

#include "core/geometry/camera.h"

namespace stereovo {

// A stereo observation triangulated into the left camera frame, with the covariance propagated
// from isotropic pixel noise: Sigma = sigma^2 J J^T, J = d p_c / d (u_l, v, u_r). The depth
// standard deviation is z^2 / (fx b) * sqrt(2) sigma, so far points are weak along the ray and
// strong across it; `sqrt_information` (S, with S^T S = Sigma^-1) encodes exactly that.
struct TriangulatedPoint {
  Eigen::Vector3d p_c = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  // S = L^-1 with L the lower Cholesky factor of the covariance (Sigma = L L^T).
  Eigen::Matrix3d sqrt_information = Eigen::Matrix3d::Identity();
};

// False (and `out` untouched) when the disparity u_l - u_r is below `min_disparity_px` (or not
// finite), the sigma is not positive, or the covariance is not numerically positive definite.
bool TriangulateStereoObservation(const StereoCamera& camera, const Eigen::Vector3d& uvu,
                                  double sigma_px, double min_disparity_px, TriangulatedPoint* out);

}  // namespace stereovo
