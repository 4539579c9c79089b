#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo {

struct PnpRansacOptions {
  int max_iterations = 200;
  double confidence = 0.999;
  double reprojection_threshold_px = 2.0;  // scaled by the observation's sigma
  int min_inliers = 10;
};

struct PnpResult {
  bool ok = false;
  Pose T_c_w = Pose::Identity();
  std::vector<bool> inliers;
  int num_inliers = 0;
  int iterations = 0;
};

// RANSAC over P3P minimal solutions (cv::solveP3P, disambiguated by the inlier count), with an
// explicit seed: the same inputs and seed give the same result. `sigma` scales the threshold per
// point (e.g. 1.2^octave). When `prior` is given, it is scored as an extra hypothesis so that a
// good prediction is never lost to an unlucky sample.
PnpResult SolvePnpRansac(const StereoCamera& camera, const std::vector<Eigen::Vector3d>& p_w,
                         const std::vector<Eigen::Vector2d>& uv, const std::vector<double>& sigma,
                         const PnpRansacOptions& options, uint64_t seed,
                         const Pose* prior = nullptr);

}  // namespace stereovo
