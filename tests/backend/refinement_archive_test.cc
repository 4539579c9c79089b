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

TEST(RefinementArchive, AppendsTheObservationsOfAKeyframeRangeInOrder) {
  RefinementArchive archive;
  archive.AddObservation(Observed(0, 5));
  archive.AddObservation(Observed(1, 2));
  archive.AddObservation(Observed(0, 2));
  archive.AddObservation(Observed(2, 7));
  std::vector<StereoObservation> out(1);  // appended after what is there
  archive.AppendObservations(0, 2, &out);
  ASSERT_EQ(out.size(), 4u);
  EXPECT_EQ(out[1].landmark_id, 5);
  EXPECT_EQ(out[2].landmark_id, 2);
  EXPECT_EQ(out[2].keyframe_id, 1);
  EXPECT_EQ(out[3].keyframe_id, 0);
  out.clear();
  archive.AppendObservations(2, 3, &out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].landmark_id, 7);
}

TEST(RefinementArchive, KeepsAndUpdatesOnlyPointsItKeeps) {
  RefinementArchive archive;
  archive.KeepPoint(1, Eigen::Vector3d(1, 0, 0));
  archive.KeepPoint(1, Eigen::Vector3d(1, 5, 0));  // kept again: replaced
  EXPECT_TRUE(archive.UpdatePoint(1, Eigen::Vector3d(1, 1, 0)));
  EXPECT_FALSE(archive.UpdatePoint(3, Eigen::Vector3d(3, 0, 0)));
  EXPECT_EQ(archive.num_points(), 1u);
  ASSERT_NE(archive.FindPoint(1), nullptr);
  EXPECT_EQ(*archive.FindPoint(1), Eigen::Vector3d(1, 1, 0));
  EXPECT_EQ(archive.FindPoint(3), nullptr);
}

TEST(RefinementArchive, DropsOldObservationsAndThePointsNothingRefersTo) {
  RefinementArchive archive;
  archive.AddObservation(Observed(0, 1));
  archive.AddObservation(Observed(1, 1));
  archive.AddObservation(Observed(0, 2));
  archive.AddObservation(Observed(2, 3));
  archive.KeepPoint(1, Eigen::Vector3d(1, 0, 0));
  archive.KeepPoint(2, Eigen::Vector3d(2, 0, 0));
  archive.KeepPoint(3, Eigen::Vector3d(3, 0, 0));
  archive.DropBefore(1);
  EXPECT_EQ(archive.num_observations(), 2u);
  EXPECT_NE(archive.FindPoint(1), nullptr);  // still observed by keyframe 1
  EXPECT_EQ(archive.FindPoint(2), nullptr);  // only keyframe 0 saw it
  EXPECT_NE(archive.FindPoint(3), nullptr);
  std::vector<StereoObservation> out;
  archive.AppendObservations(0, 3, &out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[0].keyframe_id, 1);
  EXPECT_EQ(out[1].keyframe_id, 2);
  archive.DropBefore(3);
  EXPECT_EQ(archive.num_observations(), 0u);
  EXPECT_EQ(archive.num_points(), 0u);
}

}  // namespace
}  // namespace stereovo
