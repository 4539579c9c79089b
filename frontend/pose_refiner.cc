#include "frontend/pose_refiner.h"

#include <cmath>
#include <limits>

#include <Eigen/Cholesky>

namespace stereovo {

namespace {

// Residual (whitened) and its Jacobian with respect to a left perturbation xi = (rho, phi) of
// T_c_w: p_c = exp(xi) * T_c_w * p_w. Returns the residual dimension, or 0 when behind.
int Linearize(const StereoCamera& cam, const PoseObservation& obs, const Pose& T_c_w,
              bool use_stereo, Eigen::Vector3d* r, Eigen::Matrix<double, 3, 6>* J) {
  const Eigen::Vector3d p = T_c_w * obs.p_w;
  if (p.z() < 1e-3) return 0;
  const double inv_z = 1.0 / p.z();
  const double inv_z2 = inv_z * inv_z;
  const double u = cam.fx * p.x() * inv_z + cam.cx;
  const double v = cam.fy * p.y() * inv_z + cam.cy;
  const bool stereo = use_stereo && obs.u_right >= 0.0;
  const double w = 1.0 / obs.sigma_px;
  Eigen::Matrix<double, 3, 3> dproj;  // d(u, v, u_r) / d p_c
  dproj << cam.fx * inv_z, 0.0, -cam.fx * p.x() * inv_z2, 0.0, cam.fy * inv_z,
      -cam.fy * p.y() * inv_z2, cam.fx * inv_z, 0.0,
      -(cam.fx * p.x() - cam.fx * cam.baseline) * inv_z2;
  Eigen::Matrix<double, 3, 6> dp;  // d p_c / d xi = [I, -[p]x]
  dp.leftCols<3>().setIdentity();
  dp.rightCols<3>() = -Hat(p);
  *J = w * dproj * dp;
  (*r)(0) = w * (u - obs.uv.x());
  (*r)(1) = w * (v - obs.uv.y());
  (*r)(2) = stereo ? w * (u - cam.fx * cam.baseline * inv_z - obs.u_right) : 0.0;
  if (!stereo) J->row(2).setZero();
  return stereo ? 3 : 2;
}

// Adjoint of T (for (rho, phi) ordering).
Eigen::Matrix<double, 6, 6> Adjoint(const Pose& T) {
  Eigen::Matrix<double, 6, 6> A = Eigen::Matrix<double, 6, 6>::Zero();
  A.topLeftCorner<3, 3>() = T.linear();
  A.topRightCorner<3, 3>() = Hat(T.translation()) * T.linear();
  A.bottomRightCorner<3, 3>() = T.linear();
  return A;
}

}  // namespace

double ReprojectionChi2(const StereoCamera& camera, const PoseObservation& obs, const Pose& T_c_w,
                        bool use_stereo) {
  Eigen::Vector3d r;
  Eigen::Matrix<double, 3, 6> J;
  const int dim = Linearize(camera, obs, T_c_w, use_stereo, &r, &J);
  if (dim == 0) return std::numeric_limits<double>::infinity();
  return r.squaredNorm();
}

int RefinePose(const StereoCamera& camera, const std::vector<PoseObservation>& observations,
               const PoseRefinerOptions& options, Pose* T_c_w, std::vector<bool>* inliers) {
  const size_t n = observations.size();
  inliers->assign(n, true);
  if (n < 3) return 0;
  Pose T = *T_c_w;
  // Planar: perturb T_w_c in the world by eta = (tx, 0, tz, 0, wy, 0); xi = -Ad(T_c_w) eta.
  Eigen::Matrix<double, 6, 3> planar_basis = Eigen::Matrix<double, 6, 3>::Zero();
  planar_basis(0, 0) = 1.0;
  planar_basis(2, 1) = 1.0;
  planar_basis(4, 2) = 1.0;
  int count = 0;
  for (int round = 0; round < options.rounds; ++round) {
    // The robust kernel is used in the early rounds only; the last one is plain least squares
    // on the inliers.
    const bool robust = round < options.rounds - 1;
    for (int it = 0; it < options.iterations; ++it) {
      Eigen::Matrix<double, 6, 6> H = Eigen::Matrix<double, 6, 6>::Zero();
      Eigen::Matrix<double, 6, 1> g = Eigen::Matrix<double, 6, 1>::Zero();
      int used = 0;
      for (size_t i = 0; i < n; ++i) {
        if (!(*inliers)[i]) continue;
        Eigen::Vector3d r;
        Eigen::Matrix<double, 3, 6> J;
        const int dim = Linearize(camera, observations[i], T, options.use_stereo, &r, &J);
        if (dim == 0) continue;
        const double delta = std::sqrt(dim == 3 ? options.chi2_stereo : options.chi2_mono);
        const double e = r.norm();
        const double weight = (robust && e > delta) ? delta / e : 1.0;  // Huber
        H.noalias() += weight * J.transpose() * J;
        g.noalias() += weight * J.transpose() * r;
        ++used;
      }
      if (used < 3) return 0;
      Eigen::Matrix<double, 6, 1> xi;
      if (options.planar) {
        const Eigen::Matrix<double, 6, 3> B = -Adjoint(T) * planar_basis;
        const Eigen::Matrix3d Hp = B.transpose() * H * B;
        const Eigen::Vector3d gp = B.transpose() * g;
        const Eigen::Vector3d eta = -Hp.ldlt().solve(gp);
        xi = B * eta;
      } else {
        xi = -H.ldlt().solve(g);
      }
      if (!xi.allFinite()) return 0;
      T = ExpSE3(xi) * T;
      T.linear() = NearestRotation(T.linear());
      if (xi.norm() < 1e-10) break;
    }
    count = 0;
    for (size_t i = 0; i < n; ++i) {
      const PoseObservation& obs = observations[i];
      const bool stereo = options.use_stereo && obs.u_right >= 0.0;
      const double chi2 = ReprojectionChi2(camera, obs, T, options.use_stereo);
      (*inliers)[i] = chi2 <= (stereo ? options.chi2_stereo : options.chi2_mono);
      count += (*inliers)[i];
    }
    if (count < 3) return 0;
  }
  if (!T.matrix().allFinite()) return 0;
  *T_c_w = T;
  return count;
}

}  // namespace stereovo
