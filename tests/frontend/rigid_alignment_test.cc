#include "frontend/rigid_alignment.h"

#include <random>

#include <gtest/gtest.h>

#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

Pose Motion() {
  Vector6d xi;
  xi << 0.5, -0.1, 1.5, 0.03, 0.2, -0.05;
  return ExpSE3(xi);
}

std::vector<Eigen::Vector3d> RandomPoints(int n, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> depth(5.0, 40.0);
  std::uniform_real_distribution<double> lateral(-0.5, 0.5);
  std::vector<Eigen::Vector3d> pts;
  for (int i = 0; i < n; ++i) {
    const double z = depth(rng);
    pts.emplace_back(lateral(rng) * z, 0.3 * lateral(rng) * z, z);
  }
  return pts;
}

TEST(AlignPoints, ExactOnNoiselessData) {
  const Pose T = Motion();
  const auto a = RandomPoints(50, 51);
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a) b.push_back(T * p);
  Pose est;
  ASSERT_TRUE(AlignPoints(a, b, std::vector<double>(a.size(), 1.0), &est));
  EXPECT_LT((est.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_NEAR(est.linear().determinant(), 1.0, 1e-12);
  // Three points are enough; weights do not change an exact solution.
  std::vector<double> w = {1.0, 5.0, 0.1};
  ASSERT_TRUE(AlignPoints({a[0], a[1], a[2]}, {b[0], b[1], b[2]}, w, &est));
  EXPECT_LT((est.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-8);
}

TEST(AlignPoints, WeightsFavourHeavyPoints) {
  const Pose T = Motion();
  auto a = RandomPoints(30, 52);
  std::vector<Eigen::Vector3d> b;
  for (const auto& p : a) b.push_back(T * p);
  b[0] += Eigen::Vector3d(3.0, 0.0, 0.0);  // a gross error on one point
  std::vector<double> w(a.size(), 1.0);
  Pose uniform, weighted;
  ASSERT_TRUE(AlignPoints(a, b, w, &uniform));
  w[0] = 1e-9;
  ASSERT_TRUE(AlignPoints(a, b, w, &weighted));
  EXPECT_LT(test::TranslationError(weighted, T), 1e-6);
  EXPECT_GT(test::TranslationError(uniform, T), 0.05);
}

TEST(AlignPoints, RejectsDegenerateInput) {
  Pose est = Pose::Identity();
  const auto a = RandomPoints(2, 53);
  EXPECT_FALSE(AlignPoints(a, a, {1.0, 1.0}, &est));
  const auto c = RandomPoints(5, 54);
  EXPECT_FALSE(AlignPoints(c, c, {1.0, 1.0, 1.0}, &est));              // size mismatch
  EXPECT_FALSE(AlignPoints(c, c, std::vector<double>(5, 0.0), &est));  // no weight
  // Collinear points leave the rotation about the line undetermined.
  std::vector<Eigen::Vector3d> line;
  for (int i = 0; i < 5; ++i) line.emplace_back(0.0, 0.0, 5.0 + i);
  EXPECT_FALSE(AlignPoints(line, line, std::vector<double>(5, 1.0), &est));
  EXPECT_TRUE(est.matrix().isIdentity());  // untouched on failure
}

TEST(AlignPointsRansac, RecoversMotionWithOutliers) {
  const Pose T = Motion();
  const auto a = RandomPoints(200, 55);
  std::mt19937_64 rng(56);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> b;
  std::vector<bool> is_inlier;
  for (const auto& p : a) {
    Eigen::Vector3d q = T * p + 0.01 * Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    const bool outlier = u01(rng) < 0.3;
    if (outlier) {
      // Beyond the inlier tolerance at any depth here (0.1 m + 0.002 z^2 <= 4.2 m).
      const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      q += (5.0 + 5.0 * u01(rng)) * dir.normalized();
    }
    b.push_back(q);
    is_inlier.push_back(!outlier);
  }
  Pose est;
  std::vector<bool> inliers;
  ASSERT_TRUE(AlignPointsRansac(a, b, AlignmentRansacOptions(), 7, &est, &inliers));
  ASSERT_EQ(inliers.size(), a.size());
  EXPECT_LT(test::TranslationError(est, T), 0.02);
  EXPECT_LT(test::RotationErrorDeg(est, T), 0.1);
  int kept = 0, false_inliers = 0, true_inliers = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    true_inliers += is_inlier[i];
    if (inliers[i]) (is_inlier[i] ? kept : false_inliers)++;
  }
  EXPECT_EQ(false_inliers, 0);
  EXPECT_EQ(kept, true_inliers);
  // Same seed, same answer.
  Pose again;
  std::vector<bool> inliers_again;
  ASSERT_TRUE(AlignPointsRansac(a, b, AlignmentRansacOptions(), 7, &again, &inliers_again));
  EXPECT_EQ(again.matrix(), est.matrix());
  EXPECT_EQ(inliers_again, inliers);
}

TEST(AlignPointsRansac, TooFewPoints) {
  const auto a = RandomPoints(2, 57);
  Pose est = Pose::Identity();
  std::vector<bool> inliers;
  EXPECT_FALSE(AlignPointsRansac(a, a, AlignmentRansacOptions(), 1, &est, &inliers));
  // Enough points for a sample but fewer than min_inliers.
  const auto c = RandomPoints(8, 58);
  AlignmentRansacOptions o;
  o.min_inliers = 10;
  EXPECT_FALSE(AlignPointsRansac(c, c, o, 1, &est, &inliers));
  EXPECT_TRUE(est.matrix().isIdentity());
}

}  // namespace
}  // namespace stereovo
