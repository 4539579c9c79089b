#include "backend/frame_trajectory.h"

#include <gtest/gtest.h>

namespace stereovo {
namespace {

Pose Forward(double z) {
  Pose T = Pose::Identity();
  T.translation().z() = z;
  return T;
}

StereoFeatures NoFeatures() {
  StereoFeatures f;
  f.left.descriptors = cv::Mat(0, 32, CV_8U);
  return f;
}

TEST(FrameTrajectory, FramesFollowTheirReferenceKeyframe) {
  WindowOptions window;
  window.size = 3;
  window.fixed_keyframes = 1;
  WindowMap map(window, false, [](int) { return 1.0; });
  FrameTrajectory trajectory;
  trajectory.Append(Forward(0.5), map);  // before any keyframe: held as it is
  EXPECT_EQ(trajectory.T_w_c(0, map).translation().z(), 0.5);

  trajectory.Append(Forward(1.0), map);
  trajectory.MakeNewestKeyframe(map.AddKeyframe(Forward(1.0), false, NoFeatures(), {}));
  trajectory.Append(Forward(1.5), map);
  trajectory.Append(Forward(2.0), map);
  trajectory.MakeNewestKeyframe(map.AddKeyframe(Forward(2.0), false, NoFeatures(), {}));
  trajectory.Append(Forward(2.25), map);
  ASSERT_EQ(trajectory.size(), 5u);

  // A solve moves keyframe 1 by 1 m along x: frames 3 and 4 move with it, the others do not.
  std::unique_ptr<WindowSolve> solve = map.BuildWindowSolve();
  ASSERT_NE(solve, nullptr);
  solve->problem.keyframes[1].T_c_w = (Eigen::Translation3d(1.0, 0, 0) * Forward(2.0)).inverse();
  map.ApplyWindowSolve(*solve);
  const std::vector<Pose> poses = trajectory.Poses(map);
  ASSERT_EQ(poses.size(), 5u);
  const double x[] = {0.0, 0.0, 0.0, 1.0, 1.0};
  const double z[] = {0.5, 1.0, 1.5, 2.0, 2.25};
  for (size_t i = 0; i < poses.size(); ++i) {
    EXPECT_NEAR(poses[i].translation().x(), x[i], 1e-12) << i;
    EXPECT_NEAR(poses[i].translation().z(), z[i], 1e-12) << i;
  }
}

}  // namespace
}  // namespace stereovo
