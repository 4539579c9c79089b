#include "backend/cost_functions.h"

#include <memory>
#include <random>
#include <vector>

#include <ceres/autodiff_cost_function.h>
#include <ceres/manifold.h>
#include <gtest/gtest.h>

#include "core/geometry/disparity_field.h"
#include "core/geometry/stereo_triangulation.h"
#include "support/synthetic_scene.h"
#include "tests/backend/autodiff_cost_functors.h"

namespace stereovo {
namespace {

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

// A random pose (q in Eigen order, t) and a world point that lies 2-50 m in front of it.
struct RandomState {
  Eigen::Vector4d q;
  Eigen::Vector3d t;
  Eigen::Vector3d p_w;
  Eigen::Vector3d p_c;
};

RandomState MakeState(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(2.0, 50.0);
  RandomState s;
  const Eigen::Vector3d axis = test::Draw3(&unit, rng);
  const double w = unit(*rng);
  const Eigen::Quaterniond q = Eigen::Quaterniond(w, axis.x(), axis.y(), axis.z()).normalized();
  s.q = q.coeffs();
  s.t = test::Draw3(&unit, rng) * 5.0;
  const double z = depth(*rng);
  const double x = unit(*rng) * 0.7 * z;
  const double y = unit(*rng) * 0.25 * z;
  s.p_c = Eigen::Vector3d(x, y, z);
  s.p_w = q.conjugate() * (s.p_c - s.t);
  return s;
}

// Jacobians of `cost` at `params`, with the first block (the quaternion) expressed in the
// 3-dof tangent space of ceres::EigenQuaternionManifold.
std::vector<Matrix> TangentJacobians(const ceres::CostFunction& cost,
                                     const std::vector<double*>& params) {
  const int rows = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  std::vector<Matrix> ambient;
  std::vector<double*> jac_ptrs;
  for (int32_t size : sizes) ambient.emplace_back(Matrix::Zero(rows, size));
  for (Matrix& m : ambient) jac_ptrs.push_back(m.data());
  std::vector<double> residuals(rows);
  EXPECT_TRUE(cost.Evaluate(params.data(), residuals.data(), jac_ptrs.data()));
  ceres::EigenQuaternionManifold manifold;
  Matrix plus_jacobian(4, 3);
  manifold.PlusJacobian(params[0], plus_jacobian.data());
  ambient[0] = Matrix(ambient[0] * plus_jacobian);
  return ambient;
}

// Central differences: the quaternion block is perturbed through the manifold's Plus().
std::vector<Matrix> NumericJacobians(const ceres::CostFunction& cost,
                                     const std::vector<double*>& params) {
  const int rows = cost.num_residuals();
  const std::vector<int32_t>& sizes = cost.parameter_block_sizes();
  ceres::EigenQuaternionManifold manifold;
  std::vector<Matrix> result;
  for (size_t b = 0; b < params.size(); ++b) {
    const int dof = b == 0 ? 3 : sizes[b];
    Matrix J(rows, dof);
    for (int j = 0; j < dof; ++j) {
      std::vector<double> plus(params[b], params[b] + sizes[b]);
      std::vector<double> minus = plus;
      const double h = b == 0 ? 1e-6 : 1e-6 * std::max(1.0, std::abs(params[b][j]));
      if (b == 0) {
        Eigen::Vector3d delta = Eigen::Vector3d::Zero();
        delta[j] = h;
        manifold.Plus(params[b], delta.data(), plus.data());
        delta[j] = -h;
        manifold.Plus(params[b], delta.data(), minus.data());
      } else {
        plus[j] += h;
        minus[j] -= h;
      }
      std::vector<double*> p_plus = params, p_minus = params;
      p_plus[b] = plus.data();
      p_minus[b] = minus.data();
      Eigen::VectorXd r_plus(rows), r_minus(rows);
      EXPECT_TRUE(cost.Evaluate(p_plus.data(), r_plus.data(), nullptr));
      EXPECT_TRUE(cost.Evaluate(p_minus.data(), r_minus.data(), nullptr));
      J.col(j) = (r_plus - r_minus) / (2.0 * h);
    }
    result.push_back(J);
  }
  return result;
}

double RelativeDifference(const Matrix& a, const Matrix& b) {
  return (a - b).cwiseAbs().maxCoeff() / std::max(1.0, a.cwiseAbs().maxCoeff());
}

// Analytic vs central differences (~1e-6 relative) and vs autodiff (exact up to rounding).
void ExpectJacobiansMatch(const ceres::CostFunction& analytic, const ceres::CostFunction& autodiff,
                          const std::vector<double*>& params) {
  const std::vector<Matrix> a = TangentJacobians(analytic, params);
  const std::vector<Matrix> ad = TangentJacobians(autodiff, params);
  const std::vector<Matrix> n = NumericJacobians(analytic, params);
  ASSERT_EQ(a.size(), n.size());
  for (size_t b = 0; b < a.size(); ++b) {
    EXPECT_LT(RelativeDifference(a[b], n[b]), 1e-6) << "block " << b << "\n"
                                                    << a[b] << "\nvs numeric\n"
                                                    << n[b];
    EXPECT_LT(RelativeDifference(a[b], ad[b]), 1e-10) << "block " << b << "\n"
                                                      << a[b] << "\nvs autodiff\n"
                                                      << ad[b];
  }
}

TEST(StereoReprojectionError, JacobiansMatchNumericAndAutodiff) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c) + test::Draw3(&noise, &rng);
    const double sigma = 1.2;
    StereoReprojectionError analytic(cam, uvu, sigma);
    ceres::AutoDiffCostFunction<StereoReprojectionFunctor, 3, 4, 3, 3> autodiff(
        new StereoReprojectionFunctor{StereoIntrinsics::From(cam), uvu, sigma});
    ExpectJacobiansMatch(analytic, autodiff, {s.q.data(), s.t.data(), s.p_w.data()});
  }
}

TEST(StereoReprojectionOffsetError, JacobiansMatchNumericAndAutodiff) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c) + test::Draw3(&noise, &rng);
    double offset[3] = {noise(rng), noise(rng), 0.0};
    const double flow = noise(rng);
    StereoReprojectionOffsetError analytic(cam, uvu, 1.2, flow);
    ceres::AutoDiffCostFunction<StereoReprojectionOffsetFunctor, 3, 4, 3, 3, 3> autodiff(
        new StereoReprojectionOffsetFunctor{StereoIntrinsics::From(cam), uvu, 1.2, flow});
    ExpectJacobiansMatch(analytic, autodiff, {s.q.data(), s.t.data(), s.p_w.data(), offset});
    // With the offset at 0 it is the plain stereo residual.
    double zero[3] = {0.0, 0.0, 0.0}, with[3], plain[3];
    const double* params[] = {s.q.data(), s.t.data(), s.p_w.data(), zero};
    ASSERT_TRUE(analytic.Evaluate(params, with, nullptr));
    ASSERT_TRUE(StereoReprojectionError(cam, uvu, 1.2).Evaluate(params, plain, nullptr));
    for (int i = 0; i < 3; ++i) EXPECT_EQ(with[i], plain[i]);
  }
}

// The field adds basis . (c_rows, c_columns) to the corrected u_r: the residual of an offset
// larger by that much, with the field block's Jacobian its column of the basis.
TEST(StereoReprojectionFieldError, IsTheOffsetErrorPlusTheFieldAndMatchesNumeric) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 2.0);
  for (int trial = 0; trial < 20; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c) + test::Draw3(&noise, &rng);
    const Eigen::Vector2d basis = DisparityFieldBasis(cam, uvu.x(), uvu.y());
    double offset[3] = {noise(rng), noise(rng), 0.0};
    double field[3] = {noise(rng), noise(rng), 0.0};
    const double flow = noise(rng);
    const StereoReprojectionFieldError analytic(cam, uvu, 1.2, flow, basis);
    double* params[] = {s.q.data(), s.t.data(), s.p_w.data(), offset, field};
    const std::vector<Matrix> a = TangentJacobians(analytic, {params, params + 5});
    const std::vector<Matrix> n = NumericJacobians(analytic, {params, params + 5});
    for (size_t b = 0; b < a.size(); ++b) {
      EXPECT_LT(RelativeDifference(a[b], n[b]), 1e-6) << "block " << b << "\n" << a[b];
    }
    double moved[3] = {offset[0] + basis.dot(Eigen::Vector2d(field[0], field[1])), offset[1], 0.0};
    const double* moved_params[] = {s.q.data(), s.t.data(), s.p_w.data(), moved};
    double r_field[3], r_moved[3];
    ASSERT_TRUE(analytic.Evaluate(params, r_field, nullptr));
    ASSERT_TRUE(StereoReprojectionOffsetError(cam, uvu, 1.2, flow)
                    .Evaluate(moved_params, r_moved, nullptr));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(r_field[i], r_moved[i], 1e-9);
  }
  // The basis: (y^2, -x^2) over the half image, zero at the principal point and without a size.
  const Eigen::Vector2d corner = DisparityFieldBasis(cam, cam.cx + 0.5 * cam.width, cam.cy);
  EXPECT_NEAR(corner.x(), 0.0, 1e-12);
  EXPECT_NEAR(corner.y(), -1.0, 1e-12);
  EXPECT_NEAR(DisparityFieldBasis(cam, cam.cx, cam.cy - 0.25 * cam.height).x(), 0.25, 1e-12);
  StereoCamera sizeless = cam;
  sizeless.width = 0;
  EXPECT_EQ(DisparityFieldBasis(sizeless, 0.0, 0.0), Eigen::Vector2d::Zero());
  EXPECT_NEAR(DisparityFieldAt(cam, 2.0, 3.0, cam.cx + 0.5 * cam.width, cam.cy), -3.0, 1e-12);
}

// The time offset shifts the corrected u_r by -flow * tau: the same residual as a disparity
// offset of -flow * tau.
TEST(StereoReprojectionOffsetError, TimeOffsetActsAsFlowTimesTime) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(10);
  RandomState s = MakeState(&rng);
  const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c);
  const double flow = 0.8, tau = 1.5;
  double timed[3] = {0.2, tau, 0.0}, shifted[3] = {0.2 - flow * tau, 0.0, 0.0};
  double r_timed[3], r_shifted[3];
  const double* p_timed[] = {s.q.data(), s.t.data(), s.p_w.data(), timed};
  const double* p_shifted[] = {s.q.data(), s.t.data(), s.p_w.data(), shifted};
  ASSERT_TRUE(
      StereoReprojectionOffsetError(cam, uvu, 1.0, flow).Evaluate(p_timed, r_timed, nullptr));
  ASSERT_TRUE(
      StereoReprojectionOffsetError(cam, uvu, 1.0, flow).Evaluate(p_shifted, r_shifted, nullptr));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r_timed[i], r_shifted[i], 1e-12);
}

// RightColumnFlow against a finite difference of the right image column of a point moving as
// dp/dt = w x p + v.
TEST(RightColumnFlow, MatchesTheNumericDerivativeOfTheRightColumn) {
  const StereoCamera cam = test::TestCamera();
  const StereoIntrinsics k = StereoIntrinsics::From(cam);
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    const RandomState s = MakeState(&rng);
    Eigen::Matrix<double, 6, 1> velocity;
    velocity << 0.3 * unit(rng), 0.5 * unit(rng), 0.1 * unit(rng), unit(rng), 0.2 * unit(rng),
        -25.0 * std::abs(unit(rng));
    const auto right_column = [&](double t_s) {
      const Eigen::Vector3d p =
          s.p_c + t_s * (velocity.head<3>().cross(s.p_c) + velocity.tail<3>());
      return cam.ProjectStereo(p).z();
    };
    const double h = 1e-6;                                                           // s
    const double numeric = (right_column(h) - right_column(-h)) / (2.0 * h) * 1e-3;  // px/ms
    EXPECT_NEAR(RightColumnFlow(k, s.p_c, velocity), numeric, 1e-6 + 1e-6 * std::abs(numeric));
  }
  // A pure yaw moves every far point by about fx * yaw rate: 0.33 px/ms at 0.46 rad/s.
  Eigen::Matrix<double, 6, 1> yaw = Eigen::Matrix<double, 6, 1>::Zero();
  yaw(1) = 0.46;
  EXPECT_NEAR(RightColumnFlow(k, Eigen::Vector3d(0.0, 0.0, 1e4), yaw), 1e-3 * k.fx * 0.46, 1e-3);
  EXPECT_EQ(RightColumnFlow(k, Eigen::Vector3d(0.0, 0.0, -1.0), yaw), 0.0);
}

TEST(MonoReprojectionError, JacobiansMatchNumericAndAutodiff) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(8);
  for (int trial = 0; trial < 20; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector2d uv = cam.Project(s.p_c) + Eigen::Vector2d(1.5, -0.7);
    MonoReprojectionError analytic(cam, uv, 1.0);
    ceres::AutoDiffCostFunction<MonoReprojectionFunctor, 3, 4, 3, 3> autodiff(
        new MonoReprojectionFunctor{StereoIntrinsics::From(cam), uv, 1.0});
    ExpectJacobiansMatch(analytic, autodiff, {s.q.data(), s.t.data(), s.p_w.data()});
  }
}

TEST(StereoAlignmentError, JacobiansMatchNumericAndAutodiff) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(10);
  for (int trial = 0; trial < 20; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c) + Eigen::Vector3d(0.5, 0.2, -0.4);
    TriangulatedPoint tp;
    ASSERT_TRUE(TriangulateStereoObservation(cam, uvu, 1.0, 0.1, &tp));
    StereoAlignmentError analytic(tp.p_c, tp.sqrt_information, 0.7);
    ceres::AutoDiffCostFunction<StereoAlignmentFunctor, 3, 4, 3, 3> autodiff(
        new StereoAlignmentFunctor{tp.p_c, tp.sqrt_information, 0.7});
    ExpectJacobiansMatch(analytic, autodiff, {s.q.data(), s.t.data(), s.p_w.data()});
  }
}

TEST(CostFunctions, ResidualsVanishAtTheTruth) {
  const StereoCamera cam = test::TestCamera();
  std::mt19937 rng(11);
  for (int trial = 0; trial < 10; ++trial) {
    RandomState s = MakeState(&rng);
    const Eigen::Vector3d uvu = cam.ProjectStereo(s.p_c);
    std::vector<double*> params = {s.q.data(), s.t.data(), s.p_w.data()};
    Eigen::Vector3d r3;
    ASSERT_TRUE(StereoReprojectionError(cam, uvu, 1.0).Evaluate(params.data(), r3.data(), nullptr));
    EXPECT_LT(r3.norm(), 1e-8);
    ASSERT_TRUE(
        MonoReprojectionError(cam, uvu.head<2>(), 1.0).Evaluate(params.data(), r3.data(), nullptr));
    EXPECT_LT(r3.norm(), 1e-8);
    TriangulatedPoint tp;
    ASSERT_TRUE(TriangulateStereoObservation(cam, uvu, 1.0, 0.1, &tp));
    EXPECT_LT((tp.p_c - s.p_c).norm(), 1e-9 * s.p_c.norm());
    ASSERT_TRUE(StereoAlignmentError(tp.p_c, tp.sqrt_information, 1.0)
                    .Evaluate(params.data(), r3.data(), nullptr));
    EXPECT_LT(r3.norm(), 1e-6);
  }
}

TEST(CostFunctions, PointBehindTheCameraIsRejectedNotNaN) {
  const StereoCamera cam = test::TestCamera();
  Eigen::Vector4d q(0, 0, 0, 1);
  Eigen::Vector3d t(0, 0, 0);
  Eigen::Vector3d p(1.0, 0.5, -3.0);
  std::vector<double*> params = {q.data(), t.data(), p.data()};
  Eigen::Vector3d r;
  Eigen::Matrix<double, 3, 4, Eigen::RowMajor> jq;
  Eigen::Matrix<double, 3, 3, Eigen::RowMajor> jt, jp;
  double* jacobians[] = {jq.data(), jt.data(), jp.data()};
  StereoReprojectionError cost(cam, Eigen::Vector3d(600, 180, 580), 1.0);
  EXPECT_FALSE(cost.Evaluate(params.data(), r.data(), jacobians));
  p.z() = 0.0;
  EXPECT_FALSE(cost.Evaluate(params.data(), r.data(), nullptr));
  p.z() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_FALSE(cost.Evaluate(params.data(), r.data(), nullptr));
}

TEST(TriangulateStereoObservation, CovarianceFollowsStereoGeometry) {
  const StereoCamera cam = test::TestCamera();
  const double sigma = 0.5;
  const Eigen::Vector3d p_c(2.0, -1.0, 30.0);
  TriangulatedPoint tp;
  ASSERT_TRUE(TriangulateStereoObservation(cam, cam.ProjectStereo(p_c), sigma, 0.1, &tp));
  const double fb = cam.fx * cam.baseline;
  // Depth std = z^2 / (f b) * sigma_d with sigma_d = sqrt(2) sigma (two independent u's).
  EXPECT_NEAR(std::sqrt(tp.covariance(2, 2)), p_c.z() * p_c.z() / fb * std::sqrt(2.0) * sigma,
              1e-9);
  EXPECT_TRUE((tp.sqrt_information.transpose() * tp.sqrt_information * tp.covariance)
                  .isApprox(Eigen::Matrix3d::Identity(), 1e-8));
  // Lower triangular, as an inverse Cholesky factor.
  EXPECT_EQ(tp.sqrt_information(0, 1), 0.0);
  EXPECT_EQ(tp.sqrt_information(0, 2), 0.0);
  EXPECT_EQ(tp.sqrt_information(1, 2), 0.0);

  // Zero, negative or tiny disparity and bad sigma are refused.
  EXPECT_FALSE(TriangulateStereoObservation(cam, {600, 180, 600}, sigma, 0.1, &tp));
  EXPECT_FALSE(TriangulateStereoObservation(cam, {600, 180, 601}, sigma, 0.1, &tp));
  EXPECT_FALSE(TriangulateStereoObservation(cam, {600, 180, 599.95}, sigma, 0.1, &tp));
  EXPECT_FALSE(TriangulateStereoObservation(cam, {600, 180, 590}, 0.0, 0.1, &tp));
  EXPECT_FALSE(TriangulateStereoObservation(
      cam, {600, std::numeric_limits<double>::quiet_NaN(), 590}, 1.0, 0.1, &tp));
}

}  // namespace
}  // namespace stereovo
