#include "backend/disparity_residual.h"

#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "backend/cost_functions.h"
#include "backend/host_disparity_landmark.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// Residuals and Jacobians (ambient coordinates) of `cost` at `params`.
std::vector<Matrix> Jacobians(const ceres::CostFunction& cost, const std::vector<double*>& params,
                              Eigen::Vector3d* residuals) {
  std::vector<Matrix> jacobians;
  std::vector<double*> pointers;
  for (int32_t size : cost.parameter_block_sizes()) jacobians.emplace_back(Matrix::Zero(3, size));
  for (Matrix& j : jacobians) pointers.push_back(j.data());
  EXPECT_TRUE(cost.Evaluate(params.data(), residuals->data(), pointers.data()));
  return jacobians;
}

// Central differences of every parameter, in ambient coordinates.
std::vector<Matrix> NumericJacobians(const ceres::CostFunction& cost,
                                     const std::vector<double*>& params) {
  std::vector<Matrix> result;
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  for (size_t b = 0; b < params.size(); ++b) {
    Matrix j(3, sizes[b]);
    for (int c = 0; c < sizes[b]; ++c) {
      std::vector<double> plus(params[b], params[b] + sizes[b]), minus = plus;
      const double h = 1e-6 * std::max(1.0, std::abs(params[b][c]));
      plus[c] += h;
      minus[c] -= h;
      std::vector<double*> p_plus = params, p_minus = params;
      p_plus[b] = plus.data();
      p_minus[b] = minus.data();
      Eigen::Vector3d r_plus, r_minus;
      EXPECT_TRUE(cost.Evaluate(p_plus.data(), r_plus.data(), nullptr));
      EXPECT_TRUE(cost.Evaluate(p_minus.data(), r_minus.data(), nullptr));
      j.col(c) = (r_plus - r_minus) / (2.0 * h);
    }
    result.push_back(j);
  }
  return result;
}

// The disparity form of StereoReprojectionOffsetError: u_l and v as before, the third residual
// ((u_l - u_r - δ) - (û_l - û_r)) / sigma_d; its Jacobians match central differences.
TEST(DisparityResidualError, IsTheDisparityResidualWithItsJacobian) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> depth(3.0, 120.0), unit(-1.0, 1.0);
  std::normal_distribution<double> noise(0.0, 1.5);
  const double sigma = 1.44, sigma_d = 0.72;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Quaterniond q =
        Eigen::Quaterniond(1.0, 0.1 * unit(rng), 0.1 * unit(rng), 0.1 * unit(rng)).normalized();
    Eigen::Vector4d q_coeffs = q.coeffs();
    Eigen::Vector3d t = test::Draw3(&unit, &rng);
    const double z = depth(rng);
    const Eigen::Vector3d p_c(0.5 * z * unit(rng), 0.2 * z * unit(rng), z);
    Eigen::Vector3d p_w = q.conjugate() * (p_c - t);
    const Eigen::Vector3d predicted = cam.ProjectStereo(p_c);
    const Eigen::Vector3d uvu = predicted + test::Draw3(&noise, &rng);
    double offset[3] = {noise(rng), 0.0, 0.0};
    const std::vector<double*> params = {q_coeffs.data(), t.data(), p_w.data(), offset};

    Eigen::Vector3d plain_r, r;
    const StereoReprojectionOffsetError plain(cam, uvu, sigma);
    const std::vector<Matrix> plain_j = Jacobians(plain, params, &plain_r);
    const DisparityResidualError wrapped(new StereoReprojectionOffsetError(cam, uvu, sigma),
                                         sigma / sigma_d);
    ASSERT_EQ(wrapped.parameter_block_sizes(), plain.parameter_block_sizes());
    const std::vector<Matrix> j = Jacobians(wrapped, params, &r);
    EXPECT_DOUBLE_EQ(r[0], plain_r[0]);
    EXPECT_DOUBLE_EQ(r[1], plain_r[1]);
    const double measured_d = uvu.x() - uvu.z() - offset[0];
    const double predicted_d = predicted.x() - predicted.z();
    EXPECT_NEAR(r[2], (measured_d - predicted_d) / sigma_d, 1e-9);
    const std::vector<Matrix> numeric = NumericJacobians(wrapped, params);
    for (size_t b = 0; b < j.size(); ++b) {
      EXPECT_TRUE(j[b].topRows<2>() == plain_j[b].topRows<2>()) << "block " << b;
      const double scale = std::max(1.0, j[b].cwiseAbs().maxCoeff());
      EXPECT_LT((j[b] - numeric[b]).cwiseAbs().maxCoeff() / scale, 1e-6) << "block " << b << "\n"
                                                                         << j[b] << "\nnumeric\n"
                                                                         << numeric[b];
    }
  }
}

// What the disparity form models: a left keypoint error is in both columns (the matcher finds u_r
// from u_l), so it moves u_l and leaves the disparity. The third residual ignores a shift common
// to both columns; the right column's does not.
TEST(DisparityResidualError, IgnoresAKeypointErrorCommonToBothColumns) {
  const Eigen::Vector3d uvu(400.0, 150.0, 393.5);  // u_l, v, u_r at (u, v, ρ) = (400, 150, 6.5)
  Eigen::Vector3d uvr(400.0, 150.0, 6.5);
  const Eigen::Vector3d shifted = uvu + Eigen::Vector3d(0.4, 0.0, 0.4);
  const double* params[] = {uvr.data()};
  Eigen::Vector3d column, disparity;
  ASSERT_TRUE(HostStereoObservationError(shifted, 1.0).Evaluate(params, column.data(), nullptr));
  ASSERT_TRUE(DisparityResidualError(new HostStereoObservationError(shifted, 1.0), 2.0)
                  .Evaluate(params, disparity.data(), nullptr));
  EXPECT_NEAR(column[0], 0.4, 1e-12);
  EXPECT_NEAR(column[2], 0.4, 1e-12);
  EXPECT_NEAR(disparity[0], 0.4, 1e-12);
  EXPECT_NEAR(disparity[2], 0.0, 1e-12);
}

}  // namespace
}  // namespace stereovo
