#pragma once

#include <array>
#include <memory>

#include <ceres/cost_function.h>

#include "core/util/enum_names.h"

namespace stereovo {

// What the third residual of a stereo observation measures.
//
// kRightColumn: the right image's column, (u_r - û_r) / sigma, beside (u_l - û_l) / sigma: as if
// the two columns were measured independently. They are not: the sparse matcher finds u_r as
// u_l minus a disparity aligned along the row, so the left keypoint's error (FAST corners sit on
// a pyramid level's pixel grid) is in both columns, and the disparity's own error is another,
// smaller one. The model gives the disparity a variance of 2 sigma^2 correlated with u_l, and
// counts the keypoint's error twice in the motion parallax.
//
// kDisparity: ((u_l - u_r) - (û_l - û_r)) / sigma_d, the disparity with its own sigma, beside the
// left pixel's two residuals: the covariance of a keypoint error shared by both columns plus an
// independent disparity error. The better of the two on replays, with sigma_d = sigma
// (docs/measurements.md, "Stereo residual: disparity or right column").
enum class StereoResidual { kDisparity, kRightColumn };
constexpr std::array<EnumName<StereoResidual>, 2> EnumNames(StereoResidual) {
  return {
      {{StereoResidual::kDisparity, "disparity"}, {StereoResidual::kRightColumn, "right_column"}}};
}

// Wraps a stereo cost function whose 3 residuals are (u_l - û_l, v - v̂, u_r - û_r) / sigma and
// replaces the third by the disparity's, scale * (r_0 - r_2) with scale = sigma / sigma_d; the
// Jacobian rows follow. Takes ownership of `inner`, which must have 3 residuals.
class DisparityResidualError final : public ceres::CostFunction {
 public:
  DisparityResidualError(ceres::CostFunction* inner, double scale);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  std::unique_ptr<ceres::CostFunction> inner_;
  double scale_;
};

// The third of the three whitened residuals `r` (in sigma units) in the disparity form.
inline void ToDisparityResidual(double scale, double* r) { r[2] = scale * (r[0] - r[2]); }

}  // namespace stereovo
