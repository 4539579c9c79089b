#include "frontend/pnp_ransac.h"

#include <random>

#include <gtest/gtest.h>

#include "frontend/pose_refiner.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

struct PnpProblem {
  Pose T_c_w;
  std::vector<Eigen::Vector3d> p_w;
  std::vector<Eigen::Vector2d> uv;
  std::vector<double> sigma;
  std::vector<bool> is_inlier;
};

// `n` world points in front of a camera with a known pose, projected with Gaussian noise; a
// fraction of them replaced by uniformly random pixels.
PnpProblem MakeProblem(const StereoCamera& cam, int n, double noise_px, double outlier_ratio,
                       uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, noise_px);
  PnpProblem p;
  Vector6d xi;
  xi << 0.4, -0.1, 2.0, 0.02, -0.15, 0.01;
  p.T_c_w = ExpSE3(xi);
  const Pose T_w_c = p.T_c_w.inverse();
  for (int i = 0; i < n; ++i) {
    const double z = 5.0 + 35.0 * u01(rng);
    const double u = 20.0 + (cam.width - 40.0) * u01(rng);
    const double v = 20.0 + (cam.height - 40.0) * u01(rng);
    const Eigen::Vector3d p_c = cam.BackProject(u, v, z);
    p.p_w.push_back(T_w_c * p_c);
    const bool outlier = u01(rng) < outlier_ratio;
    if (outlier) {
      p.uv.emplace_back(cam.width * u01(rng), cam.height * u01(rng));
    } else {
      p.uv.emplace_back(u + noise(rng), v + noise(rng));
    }
    p.sigma.push_back(1.0);
    p.is_inlier.push_back(!outlier);
  }
  return p;
}

TEST(SolvePnpRansac, RecoversPoseAndFlagsOutliers) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const PnpProblem p = MakeProblem(cam, 200, 0.5, 0.3, 41);
  PnpRansacOptions o;
  const PnpResult r = SolvePnpRansac(cam, p.p_w, p.uv, p.sigma, o, 1234);
  ASSERT_TRUE(r.ok);
  ASSERT_EQ(r.inliers.size(), p.p_w.size());
  // The RANSAC pose is the best P3P hypothesis (no final fit): close, not exact.
  EXPECT_LT(test::TranslationError(r.T_c_w, p.T_c_w), 0.05);
  EXPECT_LT(test::RotationErrorDeg(r.T_c_w, p.T_c_w), 0.25);
  int true_inliers = 0, kept = 0, false_inliers = 0;
  for (size_t i = 0; i < p.p_w.size(); ++i) {
    true_inliers += p.is_inlier[i];
    if (r.inliers[i]) (p.is_inlier[i] ? kept : false_inliers)++;
  }
  EXPECT_EQ(r.num_inliers, kept + false_inliers);
  EXPECT_LE(false_inliers, 1);  // a random pixel lands within 2 px of the truth very rarely
  EXPECT_GE(kept, 0.9 * true_inliers);
  EXPECT_GT(r.iterations, 0);
  EXPECT_LE(r.iterations, o.max_iterations);

  // The RANSAC inliers refined (as the frontend does) give the pose within 2 cm / 0.1 deg.
  std::vector<PoseObservation> obs;
  for (size_t i = 0; i < p.p_w.size(); ++i) {
    if (!r.inliers[i]) continue;
    PoseObservation ob;
    ob.p_w = p.p_w[i];
    ob.uv = p.uv[i];
    ob.sigma_px = 0.5;
    obs.push_back(ob);
  }
  Pose T = r.T_c_w;
  std::vector<bool> refined;
  PoseRefinerOptions ro;
  ro.use_stereo = false;
  EXPECT_GE(RefinePose(cam, obs, ro, &T, &refined), 0.9 * kept);  // 95% chi-square gate
  EXPECT_LT(test::TranslationError(T, p.T_c_w), 0.02);
  EXPECT_LT(test::RotationErrorDeg(T, p.T_c_w), 0.1);
}

TEST(SolvePnpRansac, DeterministicForTheSameSeed) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const PnpProblem p = MakeProblem(cam, 200, 0.5, 0.3, 42);
  const PnpRansacOptions o;
  const PnpResult a = SolvePnpRansac(cam, p.p_w, p.uv, p.sigma, o, 99);
  const PnpResult b = SolvePnpRansac(cam, p.p_w, p.uv, p.sigma, o, 99);
  ASSERT_TRUE(a.ok);
  EXPECT_EQ(a.T_c_w.matrix(), b.T_c_w.matrix());
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.num_inliers, b.num_inliers);
}

TEST(SolvePnpRansac, GoodPriorIsKept) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const PnpProblem p = MakeProblem(cam, 200, 0.3, 0.5, 43);
  PnpRansacOptions o;
  o.max_iterations = 1;  // one random sample cannot beat the exact prior
  const PnpResult r = SolvePnpRansac(cam, p.p_w, p.uv, p.sigma, o, 5, &p.T_c_w);
  ASSERT_TRUE(r.ok);
  int true_inliers = 0;
  for (bool b : p.is_inlier) true_inliers += b;
  EXPECT_GE(r.num_inliers, true_inliers - 2);
  EXPECT_LT(test::TranslationError(r.T_c_w, p.T_c_w), 0.05);
}

TEST(SolvePnpRansac, TooFewPointsOrInliers) {
  const StereoCamera cam = test::MakeCamera(1241, 376, 707.0, 0.54);
  const PnpProblem p = MakeProblem(cam, 3, 0.0, 0.0, 44);
  const PnpResult r = SolvePnpRansac(cam, p.p_w, p.uv, p.sigma, PnpRansacOptions(), 1);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.num_inliers, 0);
  EXPECT_TRUE(SolvePnpRansac(cam, {}, {}, {}, PnpRansacOptions(), 1).ok == false);
  // Pure noise: no hypothesis gets min_inliers.
  const PnpProblem noise = MakeProblem(cam, 60, 0.5, 1.0, 45);
  PnpRansacOptions o;
  o.min_inliers = 20;
  EXPECT_FALSE(SolvePnpRansac(cam, noise.p_w, noise.uv, noise.sigma, o, 1).ok);
}

}  // namespace
}  // namespace stereovo
