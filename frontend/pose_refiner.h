#pragma once

#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo {

// A 3D point in the world seen in the current left image at `uv`; with a stereo match the right
// image column `u_right` (< 0: none) adds a third residual that constrains depth.
struct PoseObservation {
  Eigen::Vector3d p_w;
  Eigen::Vector2d uv;
  double u_right = -1.0;
  double sigma_px = 1.0;
};

struct PoseRefinerOptions {
  int rounds = 4;            // outlier reclassification rounds (as in ORB-SLAM's pose optimization)
  int iterations = 10;       // Gauss-Newton iterations per round
  double chi2_mono = 5.991;  // 95%, 2 dof
  double chi2_stereo = 7.815;  // 95%, 3 dof
  bool use_stereo = true;
  bool planar = false;  // 3 dof: camera moves in the world x-z plane and turns about world y
};

// Motion-only refinement of T_c_w (world -> camera) by robust (Huber) Gauss-Newton on the
// whitened reprojection errors, reclassifying outliers by chi-square after each round.
// Returns the number of inliers; `inliers` is resized to the observation count. The pose is left
// unchanged when the problem is degenerate or the result would not be finite.
int RefinePose(const StereoCamera& camera, const std::vector<PoseObservation>& observations,
               const PoseRefinerOptions& options, Pose* T_c_w, std::vector<bool>* inliers);

// Squared whitened reprojection error of one observation under T_c_w (infinite if behind).
double ReprojectionChi2(const StereoCamera& camera, const PoseObservation& obs, const Pose& T_c_w,
                        bool use_stereo);

}  // namespace stereovo
