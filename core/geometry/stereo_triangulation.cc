#include "core/geometry/stereo_triangulation.h"

#include <cmath>

#include <Eigen/Cholesky>

namespace stereovo {

bool TriangulateStereoObservation(const StereoCamera& camera, const Eigen::Vector3d& uvu,
                                  double sigma_px, double min_disparity_px,
                                  TriangulatedPoint* out) {
  const double u_l = uvu.x(), v = uvu.y(), u_r = uvu.z();
  const double disparity = u_l - u_r;
  if (!uvu.allFinite() || !(disparity >= min_disparity_px) || !(disparity > 0.0) ||
      !(sigma_px > 0.0) || !std::isfinite(sigma_px)) {
    return false;
  }
  const double fb = camera.fx * camera.baseline;
  const double z = fb / disparity;
  const double xn = (u_l - camera.cx) / camera.fx;  // normalised image coordinates
  const double yn = (v - camera.cy) / camera.fy;
  const Eigen::Vector3d p_c(xn * z, yn * z, z);

  // z = fb / (u_l - u_r): dz/du_l = -z^2 / fb, dz/du_r = +z^2 / fb.
  const double dz_dul = -z * z / fb;
  const double dz_dur = -dz_dul;
  Eigen::Matrix3d J;
  J << z / camera.fx + xn * dz_dul, 0.0, xn * dz_dur,  //
      yn * dz_dul, z / camera.fy, yn * dz_dur,         //
      dz_dul, 0.0, dz_dur;
  const Eigen::Matrix3d covariance = sigma_px * sigma_px * J * J.transpose();
  const Eigen::LLT<Eigen::Matrix3d> llt(covariance);
  if (llt.info() != Eigen::Success) return false;
  const Eigen::Matrix3d L = llt.matrixL();
  const Eigen::Matrix3d sqrt_information =
      L.triangularView<Eigen::Lower>().solve(Eigen::Matrix3d::Identity());
  if (!sqrt_information.allFinite()) return false;
  out->p_c = p_c;
  out->covariance = covariance;
  out->sqrt_information = sqrt_information;
  return true;
}

}  // namespace stereovo
