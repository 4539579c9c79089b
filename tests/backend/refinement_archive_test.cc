#include "backend/refinement_archive.h"

#include <gtest/gtest.h>

namespace stereovo {
namespace {

StereoObservation Observed(int keyframe, int landmark) {
  StereoObservation o;
  o.keyframe_id = keyframe;
  o.landmark_id = landmark;
  o.uvu = Eigen::Vector3d(keyframe, landmark, -1.0);
  return o;
}

TEST(RefinementArchive, AppendsObservationsInOrderAndPointsById) {
  RefinementArchive archive;
  archive.AddObservation(Observed(0, 5));
  archive.AddObservation(Observed(0, 2));
  archive.KeepPoint(5, Eigen::Vector3d(5, 0, 0));
  archive.KeepPoint(2, Eigen::Vector3d(2, 0, 0));
  archive.KeepPoint(5, Eigen::Vector3d(5, 5, 0));  // kept again: replaced
  WindowProblem problem;
  problem.landmarks.push_back({9, Eigen::Vector3d::Zero(), false});  // appended after
  archive.AppendTo(&problem);
  ASSERT_EQ(problem.observations.size(), 2u);
  EXPECT_EQ(problem.observations[0].landmark_id, 5);
  EXPECT_EQ(problem.observations[1].landmark_id, 2);
  ASSERT_EQ(problem.landmarks.size(), 3u);
  EXPECT_EQ(problem.landmarks[1].id, 2);
  EXPECT_EQ(problem.landmarks[2].id, 5);
  EXPECT_EQ(problem.landmarks[2].p_w, Eigen::Vector3d(5, 5, 0));
  EXPECT_FALSE(problem.landmarks[2].fixed);
}

TEST(RefinementArchive, UpdatesOnlyPointsItKeeps) {
  RefinementArchive archive;
  archive.KeepPoint(1, Eigen::Vector3d(1, 0, 0));
  EXPECT_TRUE(archive.UpdatePoint(1, Eigen::Vector3d(1, 1, 0)));
  EXPECT_FALSE(archive.UpdatePoint(3, Eigen::Vector3d(3, 0, 0)));
  EXPECT_EQ(archive.num_points(), 1u);
  WindowProblem problem;
  archive.AppendTo(&problem);
  ASSERT_EQ(problem.landmarks.size(), 1u);
  EXPECT_EQ(problem.landmarks[0].p_w, Eigen::Vector3d(1, 1, 0));
}

}  // namespace
}  // namespace stereovo
