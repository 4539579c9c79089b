#include "backend/host_disparity_landmark.h"

#include <ceres/autodiff_cost_function.h>

namespace stereovo {

bool HostStereoObservationError::Evaluate(double const* const* parameters, double* residuals,
                                          double** jacobians) const {
  const double* uvr = parameters[0];
  residuals[0] = (uvu_.x() - uvr[0]) * inv_sigma_;
  residuals[1] = (uvu_.y() - uvr[1]) * inv_sigma_;
  residuals[2] = (uvu_.z() - uvr[0] + uvr[2]) * inv_sigma_;
  if (jacobians && jacobians[0]) {
    double* J = jacobians[0];  // row-major 3x3
    for (int i = 0; i < 9; ++i) J[i] = 0.0;
    J[0] = -inv_sigma_;
    J[4] = -inv_sigma_;
    J[6] = -inv_sigma_;
    J[8] = inv_sigma_;
  }
  return true;
}

ceres::CostFunction* NewHostedObservationError(const StereoIntrinsics& k,
                                               const Eigen::Vector3d& uvu, double sigma_px,
                                               bool stereo) {
  return new ceres::AutoDiffCostFunction<HostedObservationFunctor, 3, 4, 3, 4, 3, 3, 3>(
      new HostedObservationFunctor{k, uvu, sigma_px, stereo});
}

}  // namespace stereovo
