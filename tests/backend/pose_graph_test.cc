#include "backend/pose_graph.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "backend/loop_world.h"

namespace stereovo {
namespace {

constexpr double kDeg = M_PI / 180.0;

// A closed square of 4 x 25 poses (1 m apart) and the same square as drifting odometry would
// give it: every step turned by an extra 0.05 deg and 1 % too long.
struct Square {
  std::vector<Pose> truth;
  std::vector<Pose> odometry;
};

Square MakeSquare() {
  Square s;
  Pose T = Pose::Identity();
  Pose D = Pose::Identity();
  for (int side = 0; side < 4; ++side) {
    for (int i = 0; i < 25; ++i) {
      s.truth.push_back(T);
      s.odometry.push_back(D);
      Pose step = Pose::Identity();
      step.translation() = Eigen::Vector3d(0, 0, 1);
      if (i == 24) step.linear() = ExpSO3(Eigen::Vector3d(0, 90.0 * kDeg, 0));
      Pose drift = step;
      drift.translation() *= 1.01;
      drift.linear() = ExpSO3(Eigen::Vector3d(0, 0.05 * kDeg, 0)) * drift.linear();
      T = T * step;
      D = D * drift;
    }
  }
  s.truth.push_back(T);  // back at the start
  s.odometry.push_back(D);
  return s;
}

// Odometry edges with the standard deviations of the drift: 1 cm and 0.05 deg per step.
std::vector<PoseGraphEdge> OdometryEdges(const std::vector<Pose>& poses) {
  std::vector<PoseGraphEdge> edges;
  for (size_t k = 1; k < poses.size(); ++k) {
    edges.push_back({static_cast<int>(k - 1), static_cast<int>(k),
                     poses[k - 1].inverse() * poses[k], 0.01, 0.05 * kDeg, false});
  }
  return edges;
}

double EndError(const std::vector<Pose>& poses, const std::vector<Pose>& truth) {
  return (poses.back().translation() - truth.back().translation()).norm();
}

TEST(PoseGraph, ALoopEdgeRemovesTheDrift) {
  const Square s = MakeSquare();
  std::vector<Pose> poses = s.odometry;
  std::vector<PoseGraphEdge> edges = OdometryEdges(s.odometry);
  const int last = static_cast<int>(poses.size()) - 1;
  edges.push_back({0, last, s.truth[0].inverse() * s.truth.back(), 0.01, 0.01 * kDeg, true});
  std::vector<bool> fixed(poses.size(), false);
  fixed[0] = true;
  const double before = EndError(poses, s.truth);
  ASSERT_GT(before, 1.0);
  const PoseGraphSummary summary = OptimizePoseGraph(edges, fixed, 2.0, 100, &poses);
  ASSERT_TRUE(summary.usable);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_LT(EndError(poses, s.truth), 0.05);
  EXPECT_TRUE(poses[0].isApprox(s.odometry[0]));  // the gauge
  // The correction is spread along the loop: the midpoint moves too, towards the truth.
  const size_t mid = poses.size() / 2;
  EXPECT_LT((poses[mid].translation() - s.truth[mid].translation()).norm(),
            (s.odometry[mid].translation() - s.truth[mid].translation()).norm());
}

TEST(PoseGraph, WithoutLoopEdgesNothingMoves) {
  const Square s = MakeSquare();
  std::vector<Pose> poses = s.odometry;
  std::vector<bool> fixed(poses.size(), false);
  fixed[0] = true;
  ASSERT_TRUE(OptimizePoseGraph(OdometryEdges(s.odometry), fixed, 2.0, 100, &poses).usable);
  for (size_t k = 0; k < poses.size(); ++k) {
    EXPECT_LT((poses[k].translation() - s.odometry[k].translation()).norm(), 1e-6) << k;
  }
}

TEST(PoseGraph, TheRobustLossLetsAWrongLoopGo) {
  // Five loop edges between the last and the first poses, and one 10 m off among them: the
  // second, robust solve ends near where the five right ones alone put the poses.
  const Square s = MakeSquare();
  const int last = static_cast<int>(s.odometry.size()) - 1;
  std::vector<PoseGraphEdge> edges = OdometryEdges(s.odometry);
  for (int i = 0; i < 5; ++i) {
    edges.push_back(
        {i, last - 4 + i,
         s.truth[static_cast<size_t>(i)].inverse() * s.truth[static_cast<size_t>(last - 4 + i)],
         0.05, 0.1 * kDeg, true});
  }
  std::vector<bool> fixed(s.odometry.size(), false);
  fixed[0] = true;
  std::vector<Pose> right = s.odometry;
  ASSERT_TRUE(OptimizePoseGraph(edges, fixed, 2.0, 100, &right).usable);
  Pose wrong = s.truth[2].inverse() * s.truth[static_cast<size_t>(last - 2)];
  wrong.translation().x() += 10.0;
  edges.push_back({2, last - 2, wrong, 0.05, 0.1 * kDeg, true});
  std::vector<Pose> with_wrong = s.odometry;
  ASSERT_TRUE(OptimizePoseGraph(edges, fixed, 2.0, 100, &with_wrong).usable);
  EXPECT_LT(EndError(right, s.truth), 0.05);
  EXPECT_LT((with_wrong.back().translation() - right.back().translation()).norm(), 0.1);
  // Trusted like the others, it would pull the end away.
  edges.back().robust = false;
  std::vector<Pose> trusting = s.odometry;
  ASSERT_TRUE(OptimizePoseGraph(edges, fixed, 2.0, 100, &trusting).usable);
  EXPECT_GT((trusting.back().translation() - right.back().translation()).norm(), 0.5);
}

TEST(PoseGraph, Deterministic) {
  const Square s = MakeSquare();
  std::vector<PoseGraphEdge> edges = OdometryEdges(s.odometry);
  edges.push_back({0, static_cast<int>(s.odometry.size()) - 1,
                   s.truth[0].inverse() * s.truth.back(), 0.01, 0.01 * kDeg, true});
  std::vector<bool> fixed(s.odometry.size(), false);
  fixed[0] = true;
  std::vector<Pose> a = s.odometry;
  std::vector<Pose> b = s.odometry;
  OptimizePoseGraph(edges, fixed, 2.0, 100, &a);
  OptimizePoseGraph(edges, fixed, 2.0, 100, &b);
  for (size_t k = 0; k < a.size(); ++k) EXPECT_TRUE(a[k].matrix() == b[k].matrix()) << k;
}

}  // namespace
}  // namespace stereovo
