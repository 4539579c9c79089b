#include "backend/host_disparity_landmark.h"

#include <cmath>
#include <memory>
#include <random>

#include <ceres/autodiff_cost_function.h>
#include <ceres/cost_function.h>
#include <gtest/gtest.h>

#include "support/synthetic_scene.h"
#include "tests/backend/autodiff_cost_functors.h"

namespace stereovo {
namespace {

// A camera pose (q in Eigen order, t: world -> camera) near the origin, looking down +z.
struct TestPose {
  Eigen::Vector4d q;
  Eigen::Vector3d t;
  Eigen::Vector3d Apply(const Eigen::Vector3d& p_w) const {
    return Eigen::Quaterniond(q[3], q[0], q[1], q[2]) * p_w + t;
  }
};

TestPose RandomPose(std::mt19937* rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  const Eigen::Vector3d axis = test::Draw3(&unit, rng) * 0.05;
  TestPose p;
  p.q = Eigen::Quaterniond(1.0, axis.x(), axis.y(), axis.z()).normalized().coeffs();
  p.t = test::Draw3(&unit, rng) * 3.0;
  return p;
}

// The same observation residual through an anchored landmark and through its world point.
TEST(HostedObservationFunctor, EqualsTheWorldPointResidual) {
  const StereoIntrinsics k = StereoIntrinsics::From(test::TestCamera());
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  std::uniform_real_distribution<double> depth(3.0, 300.0);
  for (int trial = 0; trial < 50; ++trial) {
    const TestPose host = RandomPose(&rng);
    const TestPose obs = RandomPose(&rng);
    const double offset = 1.5 * unit(rng);
    const double z = depth(rng);
    const Eigen::Vector3d p_h(0.5 * z * unit(rng), 0.2 * z * unit(rng), z);
    const double uvr[3] = {k.fx * p_h.x() / z + k.cx, k.fy * p_h.y() / z + k.cy,
                           k.fx_b / z + offset};
    const Eigen::Quaterniond R_h(host.q[3], host.q[0], host.q[1], host.q[2]);
    const Eigen::Vector3d p_w = R_h.conjugate() * (p_h - host.t);
    const Eigen::Vector3d uvu(k.cx + 40.0 * unit(rng), k.cy + 20.0 * unit(rng), k.cx);
    const double off[3] = {offset, 0.0, 0.0};
    for (const bool stereo : {true, false}) {
      double anchored[3], world[3];
      const HostedObservationFunctor hosted{k, uvu, 1.3, stereo};
      ASSERT_TRUE(
          hosted(host.q.data(), host.t.data(), obs.q.data(), obs.t.data(), uvr, off, anchored));
      bool ok;
      if (stereo) {
        const StereoReprojectionOffsetFunctor reference{k, uvu, 1.3};
        ok = reference(obs.q.data(), obs.t.data(), p_w.data(), off, world);
      } else {
        const MonoReprojectionFunctor reference{k, uvu.head<2>(), 1.3};
        ok = reference(obs.q.data(), obs.t.data(), p_w.data(), world);
      }
      ASSERT_TRUE(ok);
      for (int i = 0; i < 3; ++i) EXPECT_NEAR(anchored[i], world[i], 1e-6) << trial;
    }
    // The host's own observation: the same as the world point's residual in the host camera.
    double own[3], own_world[3];
    const double* own_parameters[] = {uvr};
    ASSERT_TRUE(HostStereoObservationError(uvu, 1.3).Evaluate(own_parameters, own, nullptr));
    const StereoReprojectionOffsetFunctor in_host{k, uvu, 1.3};
    ASSERT_TRUE(in_host(host.q.data(), host.t.data(), p_w.data(), off, own_world));
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(own[i], own_world[i], 1e-6) << trial;
  }
}

// The host's own residual, written out for automatic derivatives.
struct HostResidualReference {
  Eigen::Vector3d uvu;
  template <typename T>
  bool operator()(const T* uvr, T* r) const {
    r[0] = (T(uvu.x()) - uvr[0]) / T(1.3);
    r[1] = (T(uvu.y()) - uvr[1]) / T(1.3);
    r[2] = (T(uvu.z()) - (uvr[0] - uvr[2])) / T(1.3);
    return true;
  }
};

TEST(HostStereoObservationError, JacobianMatchesAutodiff) {
  const Eigen::Vector3d uvu(400.0, 150.0, 390.5);
  const HostStereoObservationError analytic(uvu, 1.3);
  ceres::AutoDiffCostFunction<HostResidualReference, 3, 3> reference(
      new HostResidualReference{uvu});
  const double uvr[3] = {401.2, 149.1, 9.7};
  const double* parameters[] = {uvr};
  double r1[3], r2[3], j1[9], j2[9];
  double* jacobians1[] = {j1};
  double* jacobians2[] = {j2};
  ASSERT_TRUE(analytic.Evaluate(parameters, r1, jacobians1));
  ASSERT_TRUE(reference.Evaluate(parameters, r2, jacobians2));
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(r1[i], r2[i], 1e-12);
  for (int i = 0; i < 9; ++i) EXPECT_NEAR(j1[i], j2[i], 1e-12);
}

// A trial step of the shared offset past a far landmark's disparity puts it beyond infinity
// (ρ - δ < 0); the residual stays defined there, with finite derivatives, instead of failing the
// step for the whole problem.
TEST(HostedObservationFunctor, StaysDefinedBeyondInfiniteDepth) {
  const StereoIntrinsics k = StereoIntrinsics::From(test::TestCamera());
  std::unique_ptr<ceres::CostFunction> cost(
      NewHostedObservationError(k, Eigen::Vector3d(k.cx + 1.0, k.cy, k.cx + 0.9), 1.0, true));
  const Eigen::Vector4d q = Eigen::Quaterniond::Identity().coeffs();
  const Eigen::Vector3d t_h = Eigen::Vector3d::Zero();
  const Eigen::Vector3d t_c(0.0, 0.0, -1.0);  // one metre ahead of the host
  for (const double disparity : {0.3, 0.0, -0.2}) {
    const double uvr[3] = {k.cx + 1.0, k.cy, disparity};
    const double off[3] = {0.0, 0.0, 0.0};
    const double* parameters[] = {q.data(), t_h.data(), q.data(), t_c.data(), uvr, off};
    double r[3];
    double j[6][3 * 4];
    double* jacobians[] = {j[0], j[1], j[2], j[3], j[4], j[5]};
    ASSERT_TRUE(cost->Evaluate(parameters, r, jacobians)) << disparity;
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(std::isfinite(r[i]));
    for (const double x : j[4]) EXPECT_TRUE(std::isfinite(x));
  }
  // A point behind the observing camera is still rejected.
  const double uvr[3] = {k.cx, k.cy, 100.0};  // 3.9 m in front of the host
  const Eigen::Vector3d far_ahead(0.0, 0.0, -10.0);
  const double off[3] = {0.0, 0.0, 0.0};
  const double* parameters[] = {q.data(), t_h.data(), q.data(), far_ahead.data(), uvr, off};
  double r[3];
  EXPECT_FALSE(cost->Evaluate(parameters, r, nullptr));
}

}  // namespace
}  // namespace stereovo
