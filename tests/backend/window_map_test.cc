#include "backend/window_map.h"

#include <algorithm>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

// `n` features; feature i at pixel (10 i + 5, 20), octave i % 2, with depth (point (i, 0, 10))
// unless `without_depth` lists it.
StereoFeatures MakeFeatures(int n, const std::vector<int>& without_depth = {}) {
  StereoFeatures f;
  f.left.descriptors = cv::Mat(n, 32, CV_8U);
  for (int i = 0; i < n; ++i) {
    cv::KeyPoint kp(10.0f * i + 5.0f, 20.0f, 7.0f);
    kp.octave = i % 2;
    f.left.keypoints.push_back(kp);
    f.left.descriptors.row(i).setTo(cv::Scalar(i));
    const bool depth =
        std::find(without_depth.begin(), without_depth.end(), i) == without_depth.end();
    f.u_right.push_back(depth ? 10.0f * i : -1.0f);
    f.points.push_back(depth ? Eigen::Vector3d(i, 0, 10) : Eigen::Vector3d::Zero());
    f.trusted.push_back(depth);
  }
  return f;
}

Pose Forward(double z) {
  Pose T = Pose::Identity();
  T.translation().z() = z;
  return T;
}

WindowOptions Window(int size, int fixed_keyframes = 1) {
  WindowOptions o;
  o.size = size;
  o.fixed_keyframes = fixed_keyframes;
  return o;
}

double Sigma(int octave) { return 1.0 + octave; }

TEST(WindowMap, KeyframeFeaturesWithDepthBecomeLandmarks) {
  WindowMap map(Window(4), false, Sigma);
  EXPECT_EQ(map.AddKeyframe(Forward(1.0), false, MakeFeatures(4, {2}), {}), 0);
  EXPECT_EQ(map.num_keyframes(), 1);
  ASSERT_EQ(map.num_landmarks(), 3u);  // ids 0, 1, 2 from features 0, 1, 3
  const WindowMap::Landmark* lm = map.FindLandmark(2);
  ASSERT_NE(lm, nullptr);
  EXPECT_EQ(lm->p_w, Eigen::Vector3d(3, 0, 11));
  EXPECT_EQ(lm->octave, 1);
  ASSERT_EQ(lm->observations.size(), 1u);
  EXPECT_EQ(lm->observations[0].keyframe, 0);
  EXPECT_EQ(lm->observations[0].uvu, Eigen::Vector3d(35, 20, 30));
  EXPECT_EQ(lm->observations[0].sigma_px, 2.0);
  EXPECT_EQ(map.FindLandmark(3), nullptr);
  const std::vector<MapPoint> points = map.TrackingPoints();
  ASSERT_EQ(points.size(), 3u);
  EXPECT_EQ(points[2].id, 2);
  EXPECT_EQ(points[2].p_w, lm->p_w);
}

TEST(WindowMap, TracksExtendLandmarksInsteadOfStartingNewOnes) {
  WindowMap map(Window(4), false, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});  // landmarks 0, 1
  // Feature 1 tracks landmark 0; feature 0 tracks landmark 9, which does not exist.
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(3, {2}), {{0, 1}, {9, 0}});
  const WindowMap::Landmark* lm = map.FindLandmark(0);
  ASSERT_NE(lm, nullptr);
  EXPECT_EQ(lm->track_length, 2);
  ASSERT_EQ(lm->observations.size(), 2u);
  EXPECT_EQ(lm->observations[1].keyframe, 1);
  EXPECT_EQ(lm->observations[1].uvu, Eigen::Vector3d(15, 20, 10));
  EXPECT_EQ(lm->octave, 1);                              // the latest appearance
  EXPECT_EQ(lm->descriptor.at<unsigned char>(0, 0), 1);  // of feature 1
  EXPECT_EQ(lm->p_w, Eigen::Vector3d(0, 0, 10));         // unchanged
  // Feature 0 (its landmark is gone) starts landmark 2; feature 2 has no depth.
  EXPECT_EQ(map.num_landmarks(), 3u);
  ASSERT_NE(map.FindLandmark(2), nullptr);
  EXPECT_EQ(map.FindLandmark(2)->p_w, Eigen::Vector3d(0, 0, 11));
}

TEST(WindowMap, SlidingDropsTheOldestKeyframesObservations) {
  WindowMap map(Window(2), false, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});        // landmarks 0, 1
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(1), {{0, 0}});  // landmark 0 tracked
  map.SlideWindow();                  // room for keyframe 2: the window keeps keyframe 1 only
  EXPECT_EQ(map.num_keyframes(), 2);  // keyframes stay; only observations leave
  ASSERT_EQ(map.num_landmarks(), 1u);
  const WindowMap::Landmark* lm = map.FindLandmark(0);
  ASSERT_NE(lm, nullptr);
  ASSERT_EQ(lm->observations.size(), 1u);
  EXPECT_EQ(lm->observations[0].keyframe, 1);
  EXPECT_EQ(map.archive().num_observations(), 0u);  // no archive asked for
}

TEST(WindowMap, SlidingArchivesWhatCanConstrainAPose) {
  WindowMap map(Window(2), true, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});  // landmarks 0, 1
  map.SlideWindow();
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(1), {{0, 0}});  // 0 tracked
  map.SlideWindow();  // keyframe 0 leaves: landmark 0 keeps 1 observation, landmark 1 goes
  EXPECT_EQ(map.archive().num_observations(), 1u);  // landmark 0's by keyframe 0
  EXPECT_EQ(map.archive().num_points(), 0u);        // landmark 1: seen by one keyframe only
  map.AddKeyframe(Forward(2.0), false, MakeFeatures(1), {{0, 0}});  // 0 tracked again
  map.SlideWindow();
  map.AddKeyframe(Forward(3.0), false, MakeFeatures(1), {});  // landmark 2
  map.SlideWindow();                                          // landmark 0 leaves the window
  EXPECT_EQ(map.FindLandmark(0), nullptr);
  EXPECT_EQ(map.archive().num_observations(), 3u);
  EXPECT_EQ(map.archive().num_points(), 1u);
  EXPECT_EQ(map.num_archived_keyframes(), 2);  // the window holds keyframes 2 and 3
  const WindowProblem problem = map.RefinementProblem(0, 1, 4);
  ASSERT_EQ(problem.keyframes.size(), 4u);
  EXPECT_TRUE(problem.keyframes[0].fixed);
  EXPECT_FALSE(problem.keyframes[1].fixed);
  ASSERT_EQ(problem.landmarks.size(), 1u);  // landmark 2 is seen by one keyframe
  EXPECT_EQ(problem.landmarks[0].id, 0);
  EXPECT_EQ(problem.observations.size(), 3u);
}

TEST(WindowMap, RefinementProblemOfARangeKeepsLandmarksThatConstrainAFreePose) {
  WindowMap map(Window(2), true, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});  // landmarks 0, 1
  map.SlideWindow();
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(2), {{0, 0}, {1, 1}});  // both tracked
  map.SlideWindow();
  map.AddKeyframe(Forward(2.0), false, MakeFeatures(1), {{1, 0}});  // landmark 1 again
  map.SlideWindow();
  map.AddKeyframe(Forward(3.0), true, MakeFeatures(1), {{1, 0}});  // an anchor tracks 1
  // Keyframes 0 and 1 fixed, 2 free: landmark 0 (seen by the fixed keyframes only) is left out.
  WindowProblem problem = map.RefinementProblem(0, 2, 3);
  ASSERT_EQ(problem.keyframes.size(), 3u);
  EXPECT_TRUE(problem.keyframes[1].fixed);
  EXPECT_FALSE(problem.keyframes[2].fixed);
  ASSERT_EQ(problem.landmarks.size(), 1u);
  EXPECT_EQ(problem.landmarks[0].id, 1);
  EXPECT_EQ(problem.observations.size(), 3u);  // by keyframes 0, 1 and 2
  // The window's observations count too; the anchor is held fixed.
  problem = map.RefinementProblem(2, 3, 4);
  ASSERT_EQ(problem.keyframes.size(), 2u);
  EXPECT_TRUE(problem.keyframes[0].fixed);
  EXPECT_TRUE(problem.keyframes[1].fixed);  // the anchor
  EXPECT_TRUE(problem.landmarks.empty());   // no free keyframe observes anything
  map.DropArchivedBefore(2);
  problem = map.RefinementProblem(0, 1, 3);
  ASSERT_EQ(problem.landmarks.size(), 0u);  // only keyframe 2's observation of 1 is left
}

TEST(WindowMap, WindowSolveLeavesOutLandmarksSeenOnceInStereo) {
  WindowMap map(Window(3), false, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});  // landmarks 0, 1
  EXPECT_EQ(map.BuildWindowSolve(), nullptr);                 // one keyframe: nothing to solve
  map.AddKeyframe(Forward(1.0), true, MakeFeatures(3, {2}), {{0, 0}});  // anchor; new 2
  const std::unique_ptr<WindowSolve> solve = map.BuildWindowSolve();
  ASSERT_NE(solve, nullptr);
  EXPECT_EQ(solve->start, 0);
  EXPECT_EQ(solve->first_new_landmark, 3);
  ASSERT_EQ(solve->problem.keyframes.size(), 2u);
  EXPECT_TRUE(solve->problem.keyframes[0].fixed);  // the gauge
  EXPECT_TRUE(solve->problem.keyframes[1].fixed);  // an anchor
  ASSERT_EQ(solve->problem.landmarks.size(), 1u);  // landmark 0, seen twice
  EXPECT_EQ(solve->problem.landmarks[0].id, 0);
  EXPECT_EQ(solve->problem.observations.size(), 2u);
  const std::vector<std::pair<int, int>> riders = {{1, 0}, {2, 1}};
  EXPECT_EQ(solve->riders, riders);
  EXPECT_EQ(solve->T_w_c_before.size(), 2u);
}

TEST(WindowMap, AppliedSolveMovesRidersAndWhatCameLater) {
  WindowMap map(Window(3), false, Sigma);
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(2), {});                // landmarks 0, 1
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(2), {{0, 0}, {1, 1}});  // both tracked
  map.AddKeyframe(Forward(2.0), false, MakeFeatures(2), {{0, 0}});          // 0 tracked, new 2
  std::unique_ptr<WindowSolve> solve = map.BuildWindowSolve();
  ASSERT_NE(solve, nullptr);
  ASSERT_EQ(solve->riders, (std::vector<std::pair<int, int>>{{2, 2}}));
  // Meanwhile another keyframe comes, with a new landmark (3) and one more (4).
  map.AddKeyframe(Forward(3.0), false, MakeFeatures(2), {});
  // The solve moves keyframe 2 by 0.5 m along x, lands landmark 0 elsewhere and finds
  // landmark 1's observation by keyframe 1 an outlier.
  WindowProblem& p = solve->problem;
  p.keyframes[2].T_c_w = (Eigen::Translation3d(0.5, 0, 0) * Forward(2.0)).inverse();
  for (WindowLandmark& wl : p.landmarks) {
    if (wl.id == 0) wl.p_w = Eigen::Vector3d(0, 1, 10);
  }
  for (StereoObservation& o : p.observations) {
    o.outlier = o.landmark_id == 1 && o.keyframe_id == 1;
  }
  EXPECT_EQ(map.ApplyWindowSolve(*solve), 1);
  EXPECT_NEAR(map.keyframe(2).T_w_c.translation().x(), 0.5, 1e-12);
  EXPECT_NEAR(map.keyframe(3).T_w_c.translation().x(), 0.5, 1e-12);  // followed keyframe 2
  EXPECT_NEAR(map.keyframe(1).T_w_c.translation().x(), 0.0, 1e-12);
  EXPECT_EQ(map.FindLandmark(0)->p_w, Eigen::Vector3d(0, 1, 10));
  EXPECT_NEAR(map.FindLandmark(2)->p_w.x(), 1.5, 1e-12);  // rode with keyframe 2
  EXPECT_NEAR(map.FindLandmark(3)->p_w.x(), 0.5, 1e-12);  // created later: followed
  EXPECT_NEAR(map.FindLandmark(1)->p_w.x(), 1.0, 1e-12);
  EXPECT_EQ(map.FindLandmark(1)->observations.size(), 1u);  // the outlier went
}

// The observations keep the u_right as measured, each feature less the offset it was corrected
// by; the keyframe's point velocity reaches the window and refinement problems.
TEST(WindowMap, ObservationsUndoEachFeaturesAppliedOffset) {
  WindowMap map(Window(4), true, Sigma);
  const std::vector<double> applied = {0.5, -0.25, 0.0};
  Eigen::Matrix<double, 6, 1> velocity;
  velocity << 0.0, 0.4, 0.0, 0.0, 0.0, 20.0;
  map.AddKeyframe(Forward(0.0), false, MakeFeatures(3), {}, &applied, velocity);
  map.AddKeyframe(Forward(1.0), false, MakeFeatures(3), {{0, 0}, {1, 1}, {2, 2}});
  EXPECT_EQ(map.FindLandmark(0)->observations[0].uvu.z(), 0.0 - 0.5);
  EXPECT_EQ(map.FindLandmark(1)->observations[0].uvu.z(), 10.0 + 0.25);
  EXPECT_EQ(map.FindLandmark(2)->observations[0].uvu.z(), 20.0);
  EXPECT_EQ(map.FindLandmark(1)->observations[1].uvu.z(), 10.0);  // none applied
  const std::unique_ptr<WindowSolve> solve = map.BuildWindowSolve();
  ASSERT_NE(solve, nullptr);
  ASSERT_EQ(solve->problem.keyframes.size(), 2u);
  EXPECT_EQ(solve->problem.keyframes[0].point_velocity, velocity);
  EXPECT_TRUE(solve->problem.keyframes[1].point_velocity.isZero());
  const WindowProblem refinement = map.RefinementProblem(0, 1, 2);
  ASSERT_EQ(refinement.keyframes.size(), 2u);
  EXPECT_EQ(refinement.keyframes[0].point_velocity, velocity);
}

}  // namespace
}  // namespace stereovo
