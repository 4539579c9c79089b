#pragma once

// A world of 3D points with unique binary descriptors, seen by keyframes as the loop closer
// keeps them (backend/loop_keyframes.h): for the loop closer's tests.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "backend/loop_keyframes.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo::test {

struct LoopWorld {
  std::vector<Eigen::Vector3d> points;  // world frame
  cv::Mat descriptors;                  // one random 32-byte row per point
};

// Appends `count` points drawn uniformly in the box [lo, hi] with fresh random descriptors.
inline void AddPoints(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, int count,
                      std::mt19937* rng, LoopWorld* world) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> byte(0, 255);
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p;
    for (int c = 0; c < 3; ++c) p[c] = lo[c] + (hi[c] - lo[c]) * unit(*rng);
    world->points.push_back(p);
    cv::Mat row(1, 32, CV_8U);
    for (int c = 0; c < 32; ++c) row.at<uint8_t>(0, c) = static_cast<uint8_t>(byte(*rng));
    world->descriptors.push_back(row);
  }
}

// A camera at `position` looking along the horizontal direction `heading` (radians from +z
// towards +x), y down.
inline Pose CameraAt(const Eigen::Vector3d& position, double heading) {
  const Eigen::Vector3d z(std::sin(heading), 0.0, std::cos(heading));
  const Eigen::Vector3d y(0.0, 1.0, 0.0);
  Pose T_w_c = Pose::Identity();
  T_w_c.linear().col(0) = y.cross(z);
  T_w_c.linear().col(1) = y;
  T_w_c.linear().col(2) = z;
  T_w_c.translation() = position;
  return T_w_c;
}

// The keyframe that the camera at true pose T_w_c makes of the world: every point in view
// between 2 and 60 m, its keypoint with `noise_px` Gaussian noise (seeded by `seed`).
inline LoopKeyframe ViewOf(const LoopWorld& world, const StereoCamera& camera, const Pose& T_w_c,
                           int frame, double noise_px, uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_px);
  StereoFeatures features;
  const Pose T_c_w = T_w_c.inverse();
  for (size_t i = 0; i < world.points.size(); ++i) {
    const Eigen::Vector3d p = T_c_w * world.points[i];
    if (p.z() < 2.0 || p.z() > 60.0) continue;
    const double u = camera.fx * p.x() / p.z() + camera.cx + noise(rng);
    const double v = camera.fy * p.y() / p.z() + camera.cy + noise(rng);
    if (u < 0.0 || v < 0.0 || u >= camera.width || v >= camera.height) continue;
    const double u_right = u - camera.fx * camera.baseline / p.z() + noise(rng);
    cv::KeyPoint kp(static_cast<float>(u), static_cast<float>(v), 7.0f);
    kp.response = static_cast<float>(1.0 / p.z());  // the nearer, the stronger
    features.left.keypoints.push_back(kp);
    features.left.descriptors.push_back(world.descriptors.row(static_cast<int>(i)));
    features.u_right.push_back(static_cast<float>(u_right));
    const double z = camera.fx * camera.baseline / (u - u_right);
    features.points.emplace_back((u - camera.cx) * z / camera.fx, (v - camera.cy) * z / camera.fy,
                                 z);
    features.trusted.push_back(true);
  }
  return MakeLoopKeyframe(frame, features, 600);
}

}  // namespace stereovo::test
