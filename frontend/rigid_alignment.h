#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace stereovo {

// Weighted least-squares rigid alignment (Umeyama without scale): the T minimizing
// sum_i w_i |T * a_i - b_i|^2. Returns false when fewer than 3 points or degenerate.
bool AlignPoints(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                 const std::vector<double>& weights, Pose* T_b_a);

struct AlignmentRansacOptions {
  int max_iterations = 200;
  double inlier_threshold_m = 0.1;  // plus a depth-dependent part: z^2 * depth_tolerance_per_m2
  double depth_tolerance_per_m2 = 0.002;
  int min_inliers = 10;
};

// 3D-3D motion estimate between two sets of stereo points with RANSAC on 3-point samples, then
// a weighted refit on the inliers (weights 1 / sigma_z^2 ~ 1 / z^4). Seeded.
bool AlignPointsRansac(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                       const AlignmentRansacOptions& options, uint64_t seed, Pose* T_b_a,
                       std::vector<bool>* inliers);

}  // namespace stereovo
