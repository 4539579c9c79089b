#include "backend/loop_landmarks.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "backend/loop_closer.h"
#include "backend/loop_world.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

// A loop's inlier matches become landmarks that both keyframes observe: a's point, a's and b's
// measurements as the camera took them (without the disparity correction), the octave's sigma.
TEST(LoopLandmarks, EachInlierMatchIsAPointOfBothKeyframes) {
  const StereoCamera camera = test::TestCamera();
  test::LoopWorld world;
  std::mt19937 rng(5);
  test::AddPoints({-15, -3, 5}, {-6, 2, 60}, 500, &rng, &world);
  test::AddPoints({6, -3, 5}, {15, 2, 60}, 500, &rng, &world);
  const Pose T_w_a = test::CameraAt(Eigen::Vector3d(0, 0, 0), 0.0);
  const Pose T_w_b = test::CameraAt(Eigen::Vector3d(1.0, 0, -3.0), 4.0 * M_PI / 180.0);
  std::vector<LoopKeyframe> keyframes(8);
  keyframes[2] = test::ViewOf(world, camera, T_w_a, 20, 0.3, 1);
  keyframes[7] = test::ViewOf(world, camera, T_w_b, 70, 0.3, 2);
  keyframes[7].features[0].u_right_measured = keyframes[7].features[0].u_right - 0.5f;
  keyframes[7].features[0].octave = 2;

  const LoopVerification v = VerifyLoop(camera, keyframes[2], keyframes[7], T_w_a.inverse() * T_w_b,
                                        300.0, 1.2, LoopOptions(), 3);
  ASSERT_EQ(v.rejection, LoopRejection::kNone);
  LoopClosure loop;
  loop.keyframe_a = 2;
  loop.keyframe_b = 7;
  loop.inlier_matches = v.inlier_matches;
  const std::vector<LoopLandmark> landmarks = LoopLandmarks({loop}, keyframes, 1.2);
  ASSERT_EQ(landmarks.size(), v.inlier_matches.size());
  for (size_t i = 0; i < landmarks.size(); ++i) {
    const LoopLandmark& l = landmarks[i];
    const auto [ia, ib] = v.inlier_matches[i];
    const LoopKeyframe::Feature& fb = keyframes[7].features[static_cast<size_t>(ib)];
    EXPECT_EQ(l.keyframe_a, 2);
    EXPECT_EQ(l.keyframe_b, 7);
    EXPECT_EQ(l.in_a.keyframe_id, 2);
    EXPECT_EQ(l.in_b.keyframe_id, 7);
    EXPECT_EQ(l.in_b.uvu.z(), fb.u_right_measured);
    EXPECT_DOUBLE_EQ(l.in_b.sigma_px, std::pow(1.2, fb.octave));
    // a's point, seen from b's true pose, lands on b's measurement (noise 0.3 px, depth error).
    const Eigen::Vector3d p_b = (T_w_b.inverse() * T_w_a) * l.p_a;
    const Eigen::Vector2d uv(camera.fx * p_b.x() / p_b.z() + camera.cx,
                             camera.fy * p_b.y() / p_b.z() + camera.cy);
    EXPECT_LT((uv - l.in_b.uvu.head<2>()).norm(), 3.0) << i << " (feature " << ia << ")";
    EXPECT_EQ(l.p_a, Eigen::Vector3d(keyframes[2].features[static_cast<size_t>(ia)].x,
                                     keyframes[2].features[static_cast<size_t>(ia)].y,
                                     keyframes[2].features[static_cast<size_t>(ia)].z));
  }
}

}  // namespace
}  // namespace stereovo
