#include "frontend/pose_refiner.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

// Observations of `n` points at 5-30 m from a camera at T_c_w: left pixel and right column with
// Gaussian noise; the first `outliers` get a gross 15-30 px error on the left pixel.
std::vector<PoseObservation> MakeObservations(const StereoCamera& cam, const Pose& T_c_w, int n,
                                              double noise_px, int outliers, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  const Pose T_w_c = T_c_w.inverse();
  std::vector<PoseObservation> obs;
  for (int i = 0; i < n; ++i) {
    const double z = 5.0 + 25.0 * u01(rng);
    const double u = 20.0 + (cam.width - 40.0) * u01(rng);
    const double v = 20.0 + (cam.height - 40.0) * u01(rng);
    const Eigen::Vector3d p_c = cam.BackProject(u, v, z);
    PoseObservation o;
    o.p_w = T_w_c * p_c;
    const Eigen::Vector3d s = cam.ProjectStereo(p_c);
    o.uv = Eigen::Vector2d(s.x() + noise(rng), s.y() + noise(rng));
    o.u_right = s.z() + noise(rng);
    o.sigma_px = noise_px > 0.0 ? noise_px : 1.0;
    if (i < outliers) {
      const double angle = 2.0 * 3.14159265358979323846 * u01(rng);
      const double r = 15.0 + 15.0 * u01(rng);
      o.uv += r * Eigen::Vector2d(std::cos(angle), std::sin(angle));
    }
    obs.push_back(o);
  }
  return obs;
}

Pose TruePose() {
  Vector6d xi;
  xi << 0.3, -0.2, 1.0, 0.05, -0.1, 0.02;
  return ExpSE3(xi);
}

// T perturbed by 0.2 m of translation and 2 degrees of rotation about a mixed axis.
Pose Perturbed(const Pose& T) {
  Vector6d xi;
  xi.head<3>() = Eigen::Vector3d(1.0, -1.0, 2.0).normalized() * 0.2;
  xi.tail<3>() = Eigen::Vector3d(-1.0, 2.0, 0.5).normalized() * 2.0 * kDeg;
  return ExpSE3(xi) * T;
}

TEST(RefinePose, ConvergesFromPerturbedPose) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const Pose truth = TruePose();
  const auto obs = MakeObservations(cam, truth, 200, 0.5, 0, 61);
  Pose T = Perturbed(truth);
  ASSERT_NEAR(test::TranslationError(T, truth), 0.2, 0.05);
  ASSERT_NEAR(test::RotationErrorDeg(T, truth), 2.0, 1e-6);
  std::vector<bool> inliers;
  const int count = RefinePose(cam, obs, PoseRefinerOptions(), &T, &inliers);
  EXPECT_GE(count, 190);  // 95% chi-square gates
  ASSERT_EQ(inliers.size(), obs.size());
  EXPECT_LT(test::TranslationError(T, truth), 0.01);
  EXPECT_LT(test::RotationErrorDeg(T, truth), 0.05);
  EXPECT_TRUE(T.matrix().allFinite());
  EXPECT_NEAR(T.linear().determinant(), 1.0, 1e-9);
}

TEST(RefinePose, StereoResidualImprovesDepth) {
  // The right-image column adds a depth constraint: over many small problems (30 points each),
  // the error along the optical axis is smaller with the stereo residual than with mono only.
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const Pose truth = TruePose();
  constexpr int kTrials = 50;
  double err_stereo = 0.0, err_mono = 0.0;
  for (int trial = 0; trial < kTrials; ++trial) {
    const auto obs = MakeObservations(cam, truth, 30, 0.5, 0, 6200 + trial);
    PoseRefinerOptions o;
    std::vector<bool> inliers;
    Pose Ts = Perturbed(truth), Tm = Perturbed(truth);
    o.use_stereo = true;
    ASSERT_GT(RefinePose(cam, obs, o, &Ts, &inliers), 20);
    o.use_stereo = false;
    ASSERT_GT(RefinePose(cam, obs, o, &Tm, &inliers), 20);
    err_stereo += std::abs(Ts.translation().z() - truth.translation().z());
    err_mono += std::abs(Tm.translation().z() - truth.translation().z());
  }
  err_stereo /= kTrials;
  err_mono /= kTrials;
  EXPECT_LT(err_stereo, 0.01);
  EXPECT_LT(err_mono, 0.01);
  EXPECT_LT(err_stereo, err_mono);
}

TEST(RefinePose, FlagsOutliers) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const Pose truth = TruePose();
  const int outliers = 40;
  const auto obs = MakeObservations(cam, truth, 200, 0.5, outliers, 63);
  Pose T = Perturbed(truth);
  std::vector<bool> inliers;
  const int count = RefinePose(cam, obs, PoseRefinerOptions(), &T, &inliers);
  for (int i = 0; i < outliers; ++i) EXPECT_FALSE(inliers[i]) << i;
  int kept = 0;
  for (size_t i = outliers; i < obs.size(); ++i) kept += inliers[i];
  EXPECT_EQ(count, kept);
  EXPECT_GE(kept, 150);
  EXPECT_LT(test::TranslationError(T, truth), 0.01);
  EXPECT_LT(test::RotationErrorDeg(T, truth), 0.05);
  // Chi-square of a flagged outlier is large, of a kept point small.
  EXPECT_GT(ReprojectionChi2(cam, obs[0], T, true), 100.0);
  EXPECT_LT(ReprojectionChi2(cam, obs[outliers], T, true), 30.0);
}

TEST(RefinePose, PlanarModeStaysPlanar) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  // Planar truth: camera centre in the world x-z plane, yaw about world y only.
  Vector6d eta;
  eta << 1.0, 0.0, 3.0, 0.0, 0.3, 0.0;
  const Pose truth = ExpSE3(eta).inverse();  // T_c_w
  const auto obs = MakeObservations(cam, truth, 150, 0.5, 0, 64);
  // Planar start: 0.2 m off in x-z and 2 degrees of yaw.
  Vector6d d;
  d << 0.12, 0.0, -0.16, 0.0, 2.0 * kDeg, 0.0;
  Pose T = (ExpSE3(d) * truth.inverse()).inverse();
  PoseRefinerOptions o;
  o.planar = true;
  std::vector<bool> inliers;
  EXPECT_GE(RefinePose(cam, obs, o, &T, &inliers), 140);
  const Pose T_w_c = T.inverse();
  EXPECT_NEAR(T_w_c.translation().y(), 0.0, 1e-9);
  // Rotation about y only: the y axis is unchanged.
  EXPECT_LT((T_w_c.linear() * Eigen::Vector3d::UnitY() - Eigen::Vector3d::UnitY()).norm(), 1e-9);
  EXPECT_LT(test::TranslationError(T, truth), 0.01);
  EXPECT_LT(test::RotationErrorDeg(T, truth), 0.05);
}

TEST(RefinePose, DegenerateInputLeavesPoseUnchanged) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const Pose truth = TruePose();
  auto obs = MakeObservations(cam, truth, 50, 0.5, 0, 65);
  // All points behind the camera.
  for (auto& o : obs) {
    const Eigen::Vector3d p_c = truth * o.p_w;
    o.p_w = truth.inverse() * Eigen::Vector3d(p_c.x(), p_c.y(), -p_c.z());
  }
  Pose T = Perturbed(truth);
  const Pose start = T;
  std::vector<bool> inliers;
  EXPECT_EQ(RefinePose(cam, obs, PoseRefinerOptions(), &T, &inliers), 0);
  EXPECT_EQ(T.matrix(), start.matrix());
  EXPECT_EQ(inliers.size(), obs.size());
  EXPECT_TRUE(std::isinf(ReprojectionChi2(cam, obs[0], T, true)));
  // Fewer than three observations.
  obs = MakeObservations(cam, truth, 2, 0.5, 0, 66);
  EXPECT_EQ(RefinePose(cam, obs, PoseRefinerOptions(), &T, &inliers), 0);
  EXPECT_EQ(T.matrix(), start.matrix());
  // All points at the same place: rank-deficient normal equations, no NaN in the pose.
  obs = MakeObservations(cam, truth, 20, 0.0, 0, 67);
  for (auto& o : obs) o = obs[0];
  const int count = RefinePose(cam, obs, PoseRefinerOptions(), &T, &inliers);
  EXPECT_TRUE(T.matrix().allFinite());
  if (count == 0) {
    EXPECT_EQ(T.matrix(), start.matrix());
  }
}

}  // namespace
}  // namespace stereovo
