#include "backend/cost_functions.h"

#include <Eigen/Geometry>

namespace stereovo {
namespace {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

Eigen::Matrix3d Skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

// Writes J_r * [dpc_dq | I | dpc_dp] into whichever Jacobian blocks Ceres asked for.
template <int kRows>
void ChainPoseAndPoint(const Eigen::Matrix<double, kRows, 3>& dr_dpc, const Matrix34d& dpc_dq,
                       const Eigen::Matrix3d& dpc_dp, double** jacobians, bool has_point) {
  using RowMajorQ = Eigen::Matrix<double, kRows, 4, Eigen::RowMajor>;
  using RowMajorP = Eigen::Matrix<double, kRows, 3, Eigen::RowMajor>;
  if (jacobians[0] != nullptr) Eigen::Map<RowMajorQ>{jacobians[0]} = dr_dpc * dpc_dq;
  if (jacobians[1] != nullptr) Eigen::Map<RowMajorP>{jacobians[1]} = dr_dpc;
  if (has_point && jacobians[2] != nullptr) {
    Eigen::Map<RowMajorP>{jacobians[2]} = dr_dpc * dpc_dp;
  }
}

}  // namespace

void TransformPoint(const double* q, const double* t, const double* p, Eigen::Vector3d* p_c,
                    Eigen::Matrix3d* dpc_dp, Eigen::Matrix<double, 3, 4>* dpc_dq) {
  const Eigen::Map<const Eigen::Vector3d> v(q);  // vector part (x, y, z)
  const double w = q[3];
  const Eigen::Map<const Eigen::Vector3d> pt(p);
  const Eigen::Vector3d v_x_p = v.cross(pt);
  *p_c = pt + 2.0 * w * v_x_p + 2.0 * v.cross(v_x_p) + Eigen::Map<const Eigen::Vector3d>(t);
  if (dpc_dp != nullptr || dpc_dq != nullptr) {
    const Eigen::Matrix3d v_hat = Skew(v);
    if (dpc_dp != nullptr) {
      *dpc_dp = Eigen::Matrix3d::Identity() + 2.0 * w * v_hat + 2.0 * v_hat * v_hat;
    }
    if (dpc_dq != nullptr) {
      // d/dv [2w (v x p)] = -2w [p]x;  d/dv [2 v x (v x p)] = 2((v.p) I + v p^T - 2 p v^T).
      dpc_dq->leftCols<3>() =
          -2.0 * w * Skew(pt) + 2.0 * (v.dot(pt) * Eigen::Matrix3d::Identity() +
                                       v * pt.transpose() - 2.0 * pt * v.transpose());
      dpc_dq->col(3) = 2.0 * v_x_p;
    }
  }
}

bool ProjectStereoPoint(const StereoIntrinsics& k, const Eigen::Vector3d& p_c, Eigen::Vector3d* uvu,
                        Eigen::Matrix3d* jacobian) {
  const double z = p_c.z();
  if (!(z > kMinProjectionDepth)) return false;  // also rejects NaN
  const double inv_z = 1.0 / z;
  const double xz = p_c.x() * inv_z;
  const double yz = p_c.y() * inv_z;
  const double u = k.fx * xz + k.cx;
  *uvu << u, k.fy * yz + k.cy, u - k.fx_b * inv_z;
  if (jacobian != nullptr) {
    *jacobian << k.fx * inv_z, 0.0, -k.fx * xz * inv_z,  //
        0.0, k.fy * inv_z, -k.fy * yz * inv_z,           //
        k.fx * inv_z, 0.0, (k.fx_b * inv_z - k.fx * xz) * inv_z;
  }
  return true;
}

namespace {

// The landmark (parameters: q, t, p) moved into the camera and projected into both images,
// with the Jacobians when `want_jacobians`; false when it is not in front of the camera.
struct StereoPrediction {
  Eigen::Vector3d uvu;
  Eigen::Matrix3d dproj;   // d uvu / d p_c
  Eigen::Matrix3d dpc_dp;  // d p_c / d p
  Matrix34d dpc_dq;        // d p_c / d q
};

bool PredictStereo(const StereoIntrinsics& k, double const* const* parameters, bool want_jacobians,
                   StereoPrediction* out) {
  Eigen::Vector3d p_c;
  TransformPoint(parameters[0], parameters[1], parameters[2], &p_c,
                 want_jacobians ? &out->dpc_dp : nullptr, want_jacobians ? &out->dpc_dq : nullptr);
  return ProjectStereoPoint(k, p_c, &out->uvu, want_jacobians ? &out->dproj : nullptr);
}

}  // namespace

bool StereoReprojectionError::Evaluate(double const* const* parameters, double* residuals,
                                       double** jacobians) const {
  const bool want_jacobians = jacobians != nullptr;
  StereoPrediction f;
  if (!PredictStereo(k_, parameters, want_jacobians, &f)) return false;
  Eigen::Map<Eigen::Vector3d>{residuals} = (uvu_ - f.uvu) * inv_sigma_;
  if (want_jacobians) {
    const Eigen::Matrix3d dr_dpc = -inv_sigma_ * f.dproj;
    ChainPoseAndPoint<3>(dr_dpc, f.dpc_dq, f.dpc_dp, jacobians, true);
  }
  return true;
}

bool StereoReprojectionOffsetError::Evaluate(double const* const* parameters, double* residuals,
                                             double** jacobians) const {
  const bool want_jacobians = jacobians != nullptr;
  StereoPrediction f;
  if (!PredictStereo(k_, parameters, want_jacobians, &f)) return false;
  Eigen::Vector3d measured = uvu_;
  measured.z() += parameters[3][0] - flow_ * parameters[3][1];
  Eigen::Map<Eigen::Vector3d>{residuals} = (measured - f.uvu) * inv_sigma_;
  if (want_jacobians) {
    const Eigen::Matrix3d dr_dpc = -inv_sigma_ * f.dproj;
    ChainPoseAndPoint<3>(dr_dpc, f.dpc_dq, f.dpc_dp, jacobians, true);
    if (jacobians[3]) {
      using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
      Eigen::Map<RowMajor3> j{jacobians[3]};
      j.setZero();
      j(2, 0) = inv_sigma_;
      j(2, 1) = -flow_ * inv_sigma_;
    }
  }
  return true;
}

bool StereoReprojectionFieldError::Evaluate(double const* const* parameters, double* residuals,
                                            double** jacobians) const {
  if (!offset_.Evaluate(parameters, residuals, jacobians)) return false;
  residuals[2] += field_basis_.dot(Eigen::Map<const Eigen::Vector2d>(parameters[4])) * inv_sigma_;
  if (jacobians && jacobians[4]) {
    using RowMajor3 = Eigen::Matrix<double, 3, 3, Eigen::RowMajor>;
    Eigen::Map<RowMajor3> j{jacobians[4]};
    j.setZero();
    j(2, 0) = field_basis_.x() * inv_sigma_;
    j(2, 1) = field_basis_.y() * inv_sigma_;
  }
  return true;
}

double RightColumnFlow(const StereoIntrinsics& k, const Eigen::Vector3d& p_c,
                       const Eigen::Matrix<double, 6, 1>& velocity) {
  if (!(p_c.z() > kMinProjectionDepth)) return 0.0;
  const Eigen::Vector3d dp = velocity.head<3>().cross(p_c) + velocity.tail<3>();
  const double x_right = p_c.x() - k.fx_b / k.fx;  // the right camera sits baseline along x
  const double du_dt = k.fx * (dp.x() * p_c.z() - x_right * dp.z()) / (p_c.z() * p_c.z());
  return 1e-3 * du_dt;
}

bool MonoReprojectionError::Evaluate(double const* const* parameters, double* residuals,
                                     double** jacobians) const {
  const bool want_jacobians = jacobians != nullptr;
  StereoPrediction f;
  if (!PredictStereo(k_, parameters, want_jacobians, &f)) return false;
  Eigen::Map<Eigen::Vector2d>{residuals} = (uv_ - f.uvu.head<2>()) * inv_sigma_;
  residuals[2] = 0.0;
  if (want_jacobians) {
    Eigen::Matrix3d dr_dpc = -inv_sigma_ * f.dproj;
    dr_dpc.row(2).setZero();
    ChainPoseAndPoint<3>(dr_dpc, f.dpc_dq, f.dpc_dp, jacobians, true);
  }
  return true;
}

bool StereoAlignmentError::Evaluate(double const* const* parameters, double* residuals,
                                    double** jacobians) const {
  Eigen::Vector3d p_c;
  Eigen::Matrix3d dpc_dp;
  Matrix34d dpc_dq;
  const bool want_jacobians = jacobians != nullptr;
  TransformPoint(parameters[0], parameters[1], parameters[2], &p_c,
                 want_jacobians ? &dpc_dp : nullptr, want_jacobians ? &dpc_dq : nullptr);
  Eigen::Map<Eigen::Vector3d>{residuals} = weighted_sqrt_info_ * (p_c - p_c_measured_);
  if (want_jacobians) ChainPoseAndPoint<3>(weighted_sqrt_info_, dpc_dq, dpc_dp, jacobians, true);
  return true;
}

}  // namespace stereovo
