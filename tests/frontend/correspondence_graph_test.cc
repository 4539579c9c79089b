#include "frontend/correspondence_graph.h"

#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "core/geometry/se3.h"

namespace stereovo {
namespace {

constexpr int kInliers = 100;
constexpr int kOutliers = 30;

struct Candidates {
  std::vector<Eigen::Vector3d> a, b;
  std::vector<bool> is_inlier;
};

// 100 points in front of the camera (depth 5-40 m) seen again after a known rigid motion, with
// 1 cm noise, plus 30 outliers displaced by 1-5 m in the second set, shuffled together.
Candidates MakeCandidates(uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> depth(5.0, 40.0);
  std::uniform_real_distribution<double> lateral(-0.5, 0.5);
  std::uniform_real_distribution<double> displacement(1.0, 5.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::normal_distribution<double> unit(0.0, 1.0);
  Vector6d xi;
  xi << 0.3, -0.05, 1.2, 0.01, 0.05, -0.02;
  const Pose motion = ExpSE3(xi);
  Candidates c;
  for (int i = 0; i < kInliers + kOutliers; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d a(lateral(rng) * z, 0.3 * lateral(rng) * z, z);
    Eigen::Vector3d b = motion * a + Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
    const bool outlier = i >= kInliers;
    if (outlier) {
      const Eigen::Vector3d dir(unit(rng), unit(rng), unit(rng));
      b += displacement(rng) * dir.normalized();
    }
    c.a.push_back(a);
    c.b.push_back(b);
    c.is_inlier.push_back(!outlier);
  }
  // Shuffle so that the index says nothing about the class.
  std::vector<int> order(c.a.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  Candidates s;
  for (int k : order) {
    s.a.push_back(c.a[k]);
    s.b.push_back(c.b[k]);
    s.is_inlier.push_back(c.is_inlier[k]);
  }
  return s;
}

TEST(GreedyConsistentClique, KeepsInliersRejectsOutliers) {
  const Candidates c = MakeCandidates(31);
  CliqueOptions o;
  o.abs_tolerance_m = 0.05;        // 1 cm noise per coordinate: distance noise well below this
  o.depth_tolerance_per_m2 = 0.0;  // the noise here does not grow with depth
  const std::vector<int> clique = GreedyConsistentClique(c.a, c.b, o);
  int inliers = 0, outliers = 0;
  for (int k : clique) (c.is_inlier[k] ? inliers : outliers)++;
  EXPECT_EQ(outliers, 0);
  EXPECT_GE(inliers, kInliers - 3);
  EXPECT_TRUE(std::is_sorted(clique.begin(), clique.end()));
  EXPECT_EQ(std::adjacent_find(clique.begin(), clique.end()), clique.end());  // no duplicates
  // Every pair in the result preserves its distance within the tolerance.
  for (size_t i = 0; i < clique.size(); ++i) {
    for (size_t j = i + 1; j < clique.size(); ++j) {
      const double da = (c.a[clique[i]] - c.a[clique[j]]).norm();
      const double db = (c.b[clique[i]] - c.b[clique[j]]).norm();
      ASSERT_LE(std::abs(da - db), o.abs_tolerance_m + 1e-12);
    }
  }
}

TEST(GreedyConsistentClique, DepthToleranceKeepsNoisyFarPoints) {
  // Stereo depth noise grows with z^2: sigma_z = 0.0005 z^2 (0.8 m at 40 m) along the ray.
  std::mt19937_64 rng(32);
  std::uniform_real_distribution<double> depth(5.0, 40.0);
  std::uniform_real_distribution<double> lateral(-0.4, 0.4);
  std::normal_distribution<double> unit(0.0, 1.0);
  std::vector<Eigen::Vector3d> a, b;
  for (int i = 0; i < 80; ++i) {
    const double z = depth(rng);
    const Eigen::Vector3d p(lateral(rng) * z, 0.2 * lateral(rng) * z, z);
    a.push_back(p * (1.0 + 0.0005 * z * unit(rng)));
    b.push_back(p * (1.0 + 0.0005 * z * unit(rng)));  // identity motion, independent noise
  }
  CliqueOptions o;  // defaults: 0.002 per m^2, about 2.8 sigma per point
  const size_t with_depth_term = GreedyConsistentClique(a, b, o).size();
  o.depth_tolerance_per_m2 = 0.0;
  const size_t without = GreedyConsistentClique(a, b, o).size();
  EXPECT_GE(with_depth_term, 76u);
  EXPECT_LT(without, with_depth_term);
}

TEST(GreedyConsistentClique, EmptyInput) {
  EXPECT_TRUE(GreedyConsistentClique({}, {}, CliqueOptions()).empty());
  // Mismatched sizes use the common prefix; one empty side gives nothing.
  EXPECT_TRUE(GreedyConsistentClique({Eigen::Vector3d(0, 0, 5)}, {}, CliqueOptions()).empty());
}

TEST(GreedyConsistentClique, SinglePointIsItsOwnClique) {
  const std::vector<int> c = GreedyConsistentClique({Eigen::Vector3d(0, 0, 5)},
                                                    {Eigen::Vector3d(1, 0, 6)}, CliqueOptions());
  EXPECT_EQ(c, std::vector<int>({0}));
}

TEST(GreedyConsistentClique, MaxNodesKeepsTheNearest) {
  const Candidates c = MakeCandidates(33);
  CliqueOptions o;
  o.depth_tolerance_per_m2 = 0.0;
  o.max_nodes = 40;
  const std::vector<int> clique = GreedyConsistentClique(c.a, c.b, o);
  EXPECT_LE(clique.size(), 40u);
  EXPECT_GE(clique.size(), 20u);  // about 3/4 of the 40 nearest are inliers
  // Only the 40 nearest candidates (by depth in the second set) take part.
  std::vector<double> zb;
  for (const auto& p : c.b) zb.push_back(p.z());
  std::sort(zb.begin(), zb.end());
  const double z40 = zb[39];
  for (int k : clique) {
    EXPECT_LE(c.b[k].z(), z40);
    EXPECT_TRUE(c.is_inlier[k]);
  }
}

}  // namespace
}  // namespace stereovo
