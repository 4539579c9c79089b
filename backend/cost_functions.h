#pragma once

#include <ceres/sized_cost_function.h>
#include <Eigen/Core>

#include "core/geometry/camera.h"

namespace stereovo {

// Analytic-Jacobian cost functions for the window and batch problems.
//
// Parameter blocks: the world -> camera rotation as a unit quaternion in Eigen memory order
// (x, y, z, w; use ceres::EigenQuaternionManifold), the translation t (3) and, where present,
// the landmark p_w (3); p_c = R p_w + t. Jacobians are with respect to the ambient quaternion
// coordinates, as Ceres expects; the manifold maps them to the 3-dof tangent space.
//
// Every residual is whitened (divided by its standard deviation) so that a robust loss scale and
// a chi-square threshold can be expressed in sigma units.
//
// Depth guard: when the point is at or behind kMinDepth in front of the camera, Evaluate()
// returns false. Ceres then rejects the trial step (a residual is never NaN or infinite);
// callers must not build a problem whose *initial* state fails this guard.

// Smallest camera-frame depth (metres) at which a projection is evaluated.
inline constexpr double kMinProjectionDepth = 1e-3;

// Pinhole constants shared by the functors; a small value type.
struct StereoIntrinsics {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double fx_b = 0.0;  // fx * baseline: u_right = u_left - fx_b / z
  static StereoIntrinsics From(const StereoCamera& camera) {
    return {camera.fx, camera.fy, camera.cx, camera.cy, camera.fx * camera.baseline};
  }
};

// residual = (u_l - û_l, v - v̂, u_r - û_r) / sigma. Parameters: q (4), t (3), p_w (3).
class StereoReprojectionError final : public ceres::SizedCostFunction<3, 4, 3, 3> {
 public:
  StereoReprojectionError(const StereoCamera& camera, const Eigen::Vector3d& uvu, double sigma_px)
      : k_(StereoIntrinsics::From(camera)), uvu_(uvu), inv_sigma_(1.0 / sigma_px) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoIntrinsics k_;
  Eigen::Vector3d uvu_;
  double inv_sigma_;
};

// The same with the right camera's disparity offset δ (measured minus true disparity, px) and
// its exposure time offset τ (ms after the left) as a fourth parameter: the measured u_r is
// corrected to u_r + δ - flow τ, where flow is the right image's motion of the point (du_r/dt,
// px/ms, a constant of the observation: RightColumnFlow), so residual = (u_l - û_l, v - v̂,
// u_r + δ - flow τ - û_r) / sigma. Parameters: q (4), t (3), p_w (3), (δ, τ, pad) (3).
// The offset block is 3 wide, its last entry unused (zero Jacobian column; the solver pins it
// with a prior): with every parameter block 3 wide in the tangent space Ceres keeps its
// fixed-size <3,3,3> Schur eliminator; a 1-wide block made window solves 55 % slower.
class StereoReprojectionOffsetError final : public ceres::SizedCostFunction<3, 4, 3, 3, 3> {
 public:
  StereoReprojectionOffsetError(const StereoCamera& camera, const Eigen::Vector3d& uvu,
                                double sigma_px, double flow_px_per_ms = 0.0)
      : k_(StereoIntrinsics::From(camera)),
        uvu_(uvu),
        inv_sigma_(1.0 / sigma_px),
        flow_(flow_px_per_ms) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoIntrinsics k_;
  Eigen::Vector3d uvu_;
  double inv_sigma_;
  double flow_;
};

// The same with a static disparity field as a fifth parameter (DisparityOffsetTerm's
// field_rows_px, field_columns_px, and a pad; the pad as the offset block's): the measured u_r is
// corrected to u_r + δ - flow τ + basis . (c_rows, c_columns), with the observation's
// DisparityFieldBasis a constant.
class StereoReprojectionFieldError final : public ceres::SizedCostFunction<3, 4, 3, 3, 3, 3> {
 public:
  StereoReprojectionFieldError(const StereoCamera& camera, const Eigen::Vector3d& uvu,
                               double sigma_px, double flow_px_per_ms,
                               const Eigen::Vector2d& field_basis)
      : offset_(camera, uvu, sigma_px, flow_px_per_ms),
        field_basis_(field_basis),
        inv_sigma_(1.0 / sigma_px) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoReprojectionOffsetError offset_;
  Eigen::Vector2d field_basis_;
  double inv_sigma_;
};

// du_r/dt of the right image column of a camera-frame point p_c (px per ms) when static points
// move as dp/dt = velocity.head(3) x p + velocity.tail(3) (rad/s, m/s); 0 when z <= kMinDepth.
double RightColumnFlow(const StereoIntrinsics& k, const Eigen::Vector3d& p_c,
                       const Eigen::Matrix<double, 6, 1>& velocity);

// Left image only: residual = (u_l - û_l, v - v̂, 0) / sigma. Parameters: q (4), t (3), p_w (3).
// The third residual is identically zero (zero Jacobian row): padding monocular observations to
// the stereo row size keeps every row block 3 wide, so Ceres can use its fixed-size <3,3,3>
// Schur eliminator; one mixed-size row makes it fall back to the slower dynamic one
// (docs/measurements.md, "Fixed-size Schur eliminator").
class MonoReprojectionError final : public ceres::SizedCostFunction<3, 4, 3, 3> {
 public:
  MonoReprojectionError(const StereoCamera& camera, const Eigen::Vector2d& uv, double sigma_px)
      : k_(StereoIntrinsics::From(camera)), uv_(uv), inv_sigma_(1.0 / sigma_px) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  StereoIntrinsics k_;
  Eigen::Vector2d uv_;
  double inv_sigma_;
};

// 3D alignment: residual = weight * S (R p_w + t - p_c_measured), where p_c_measured is the
// triangulated stereo observation and S its sqrt-information (S^T S = Sigma^-1; see
// stereo_triangulation.h). Linear in p_c, so no depth guard is needed. Parameters: q, t, p_w.
class StereoAlignmentError final : public ceres::SizedCostFunction<3, 4, 3, 3> {
 public:
  StereoAlignmentError(const Eigen::Vector3d& p_c_measured, const Eigen::Matrix3d& sqrt_information,
                       double weight)
      : p_c_measured_(p_c_measured), weighted_sqrt_info_(weight * sqrt_information) {}
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  Eigen::Vector3d p_c_measured_;
  Eigen::Matrix3d weighted_sqrt_info_;
};

// Helpers shared with the optimizers' own residual evaluation (chi-square tests).

// p_c = R(q) p + t with R(q) p = p + 2w (v x p) + 2 v x (v x p), q = (v, w) in Eigen order.
// Optionally the 3x3 matrix M with p_c = M p + t (R for a unit quaternion) and d p_c / d q (3x4).
void TransformPoint(const double* q, const double* t, const double* p, Eigen::Vector3d* p_c,
                    Eigen::Matrix3d* dpc_dp, Eigen::Matrix<double, 3, 4>* dpc_dq);

// Predicted (u_left, v, u_right) of a camera-frame point; false when z <= kMinProjectionDepth.
// Optionally the 3x3 Jacobian with respect to p_c.
bool ProjectStereoPoint(const StereoIntrinsics& k, const Eigen::Vector3d& p_c, Eigen::Vector3d* uvu,
                        Eigen::Matrix3d* jacobian);

}  // namespace stereovo
