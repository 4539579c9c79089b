#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo {

class ConfigReader;

// Options of the per-frame motion-only refinement; config keys "backend.pose_only.<name>".
struct PoseOnlyOptions {
  // Like ORB-SLAM's PoseOptimization: `rounds` rounds of at most `iterations_per_round`
  // Levenberg-Marquardt iterations on the current inliers, then every point (also earlier
  // outliers) is re-classified by its chi-square error at the new pose.
  int rounds = 4;
  int iterations_per_round = 10;
  std::string loss = "huber";          // huber | cauchy | none
  double chi2_threshold = 7.815;       // stereo, 95 % with 3 dof
  double chi2_threshold_mono = 5.991;  // monocular (u_right < 0), 95 % with 2 dof
  // The robust loss scale (sigma units) is sqrt(chi2 threshold) of the residual's dof, times
  // this factor.
  double loss_scale_factor = 1.0;
  int min_inliers = 10;       // fewer inliers at the end: failure
  double min_depth = 0.1;     // metres; shallower points are outliers
  double max_depth = 1000.0;  // metres; deeper points are outliers

  void Validate() const;  // throws InputError naming "backend.pose_only.<key>"
  void Read(ConfigReader* config);
};

// Motion-only refinement of T_c_w (world -> camera, 6 dof) against fixed world points p_w[i]
// observed at uvu[i] = (u_left, v, u_right) pixels with standard deviation sigma[i] (an empty
// `sigma` means 1 px everywhere). uvu[i].z() < 0 marks a monocular observation (2 residuals).
// `inlier` is resized to p_w.size() and holds the final classification. Returns true and updates
// *T_c_w when the result is finite with at least min_inliers inliers; otherwise leaves *T_c_w
// unchanged and returns false. An own dense Gauss-Newton/LM (6x6 normal equations): this runs
// every frame and Ceres' per-problem overhead would dominate. Deterministic.
// Throws std::invalid_argument when the vector sizes disagree, InputError for bad options.
bool RefinePoseOnly(const StereoCamera& camera, const PoseOnlyOptions& options,
                    const std::vector<Eigen::Vector3d>& p_w,
                    const std::vector<Eigen::Vector3d>& uvu, const std::vector<double>& sigma,
                    Pose* T_c_w, std::vector<bool>* inlier);

}  // namespace stereovo
