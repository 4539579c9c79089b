#include "backend/disparity_residual.h"

#include <vector>

namespace stereovo {

DisparityResidualError::DisparityResidualError(ceres::CostFunction* inner, double scale)
    : inner_(inner), scale_(scale) {
  *mutable_parameter_block_sizes() = inner_->parameter_block_sizes();
  set_num_residuals(3);
}

bool DisparityResidualError::Evaluate(double const* const* parameters, double* residuals,
                                      double** jacobians) const {
  if (!inner_->Evaluate(parameters, residuals, jacobians)) return false;
  ToDisparityResidual(scale_, residuals);
  if (jacobians == nullptr) return true;
  const std::vector<int32_t>& sizes = parameter_block_sizes();
  for (size_t b = 0; b < sizes.size(); ++b) {
    double* j = jacobians[b];  // row-major, 3 x sizes[b]
    if (j == nullptr) continue;
    const int n = sizes[b];
    for (int c = 0; c < n; ++c) j[2 * n + c] = scale_ * (j[c] - j[2 * n + c]);
  }
  return true;
}

}  // namespace stereovo
