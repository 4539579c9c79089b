#include "backend/refinement_archive.h"

#include <cmath>
#include <stdexcept>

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

// Points are kept by id in any order (a landmark older than every kept one may leave the window
// later), and dropping frees ids at both ends without losing the ones still referred to.
TEST(RefinementArchive, KeepsPointsOfIdsInAnyOrder) {
  RefinementArchive archive;
  archive.KeepPoint(10, Eigen::Vector3d(10, 0, 0));
  archive.KeepPoint(5, Eigen::Vector3d(5, 0, 0));
  archive.KeepPoint(20, Eigen::Vector3d(20, 0, 0));
  archive.KeepPoint(12, Eigen::Vector3d(12, 0, 0));
  EXPECT_EQ(archive.num_points(), 4u);
  for (const int id : {5, 10, 12, 20}) {
    ASSERT_NE(archive.FindPoint(id), nullptr) << id;
    EXPECT_EQ(archive.FindPoint(id)->x(), id);
  }
  for (const int id : {-1, 4, 6, 11, 19, 21}) EXPECT_EQ(archive.FindPoint(id), nullptr) << id;
  EXPECT_FALSE(archive.UpdatePoint(11, Eigen::Vector3d(11, 0, 0)));
  archive.AddObservation(Observed(3, 10));
  archive.AddObservation(Observed(4, 12));
  archive.AddObservation(Observed(1, 5));
  archive.AddObservation(Observed(1, 20));
  archive.DropBefore(2);  // 5 and 20 are only seen by keyframe 1
  EXPECT_EQ(archive.num_points(), 2u);
  EXPECT_EQ(archive.FindPoint(5), nullptr);
  EXPECT_EQ(archive.FindPoint(20), nullptr);
  ASSERT_NE(archive.FindPoint(10), nullptr);
  EXPECT_EQ(*archive.FindPoint(12), Eigen::Vector3d(12, 0, 0));
  archive.KeepPoint(3, Eigen::Vector3d(3, 0, 0));  // below every kept id again
  EXPECT_EQ(*archive.FindPoint(3), Eigen::Vector3d(3, 0, 0));
  EXPECT_EQ(*archive.FindPoint(10), Eigen::Vector3d(10, 0, 0));
  EXPECT_EQ(archive.num_points(), 3u);
}

// Kept compactly, an observation still comes back bit for bit: float pixel coordinates, a
// u_right that is no float (a measurement less a double offset), and each octave's sigma.
TEST(RefinementArchive, GivesObservationsBackExactly) {
  RefinementArchive archive;
  std::vector<StereoObservation> in;
  for (int i = 0; i < 40; ++i) {
    StereoObservation o = Observed(i / 4, 1000 + i);
    // Float arithmetic: GCC 12's vectorizer at -O2 drops a double-to-float cast here.
    const float u_left = 12.3456f * static_cast<float>(i);
    const float v = 370.1f - 0.37f * static_cast<float>(i);
    o.uvu = Eigen::Vector3d(u_left, v, i % 5 == 0 ? -1.0 : 3.1 * i - 0.1234567891234);
    o.sigma_px = std::pow(1.2, i % 8);
    in.push_back(o);
    archive.AddObservation(o);
  }
  std::vector<StereoObservation> out;
  archive.AppendObservations(0, 10, &out);
  ASSERT_EQ(out.size(), in.size());
  for (size_t i = 0; i < in.size(); ++i) {
    EXPECT_EQ(out[i].keyframe_id, in[i].keyframe_id);
    EXPECT_EQ(out[i].landmark_id, in[i].landmark_id);
    EXPECT_EQ(out[i].uvu, in[i].uvu);
    EXPECT_EQ(out[i].sigma_px, in[i].sigma_px);
    EXPECT_FALSE(out[i].outlier);
  }
}

TEST(RefinementArchive, RefusesWhatItCannotKeepExactly) {
  RefinementArchive archive;
  StereoObservation o = Observed(1, 2);
  o.uvu.x() = 0.1;  // no float
  EXPECT_THROW(archive.AddObservation(o), std::invalid_argument);
  o = Observed(1, 2);
  o.outlier = true;
  EXPECT_THROW(archive.AddObservation(o), std::invalid_argument);
  EXPECT_THROW(archive.AddObservation(Observed(1 << 24, 2)), std::length_error);
  EXPECT_THROW(archive.AddObservation(Observed(-1, 2)), std::length_error);
  for (int i = 0; i < 256; ++i) {
    o = Observed(1, i);
    o.sigma_px = 1.0 + i;
    archive.AddObservation(o);
  }
  o.sigma_px = 0.5;  // the 257th distinct sigma
  EXPECT_THROW(archive.AddObservation(o), std::invalid_argument);
  EXPECT_EQ(archive.num_observations(), 256u);
}

}  // namespace
}  // namespace stereovo
