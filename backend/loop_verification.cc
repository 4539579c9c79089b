#include "backend/loop_verification.h"

#include <cmath>
#include <vector>

#include "backend/loop_candidates.h"
#include "frontend/map_matcher.h"
#include "frontend/pnp_ransac.h"
#include "frontend/pose_refiner.h"

namespace stereovo {
PoseDifference DifferenceOf(const Pose& x, const Pose& y) {
  const Pose delta = x.inverse() * y;
  return {delta.translation().norm(), RotationAngle(delta.linear()) * 180.0 / M_PI};
}

LoopVerification VerifyLoop(const StereoCamera& camera, const LoopKeyframe& a,
                            const LoopKeyframe& b, const Pose& odometry_T_a_b, double path_m,
                            double octave_scale, const LoopOptions& options, uint64_t seed) {
  LoopVerification result;
  const std::vector<MapPoint> points = a.Points();
  const StereoFeatures features = b.Features();
  const std::vector<Match> matches = MatchByDescriptor(points, features, options.matcher);
  result.matches = static_cast<int>(matches.size());
  if (result.matches < options.min_inliers) {
    result.rejection = LoopRejection::kFewMatches;
    return result;
  }

  std::vector<Eigen::Vector3d> p_a;
  std::vector<Eigen::Vector2d> uv;
  std::vector<double> sigma;
  std::vector<PoseObservation> observations;
  for (const Match& m : matches) {
    const cv::KeyPoint& kp = features.left.keypoints[static_cast<size_t>(m.second)];
    p_a.push_back(points[static_cast<size_t>(m.first)].p_w);
    uv.emplace_back(kp.pt.x, kp.pt.y);
    sigma.push_back(std::pow(octave_scale, kp.octave));
    observations.push_back(
        {p_a.back(), uv.back(), features.u_right[static_cast<size_t>(m.second)], sigma.back()});
  }
  const PnpResult pnp = SolvePnpRansac(camera, p_a, uv, sigma, options.ransac, seed);
  if (!pnp.ok) {
    result.rejection = LoopRejection::kNoPose;
    return result;
  }
  Pose T_b_a = pnp.T_c_w;
  std::vector<bool> inliers;
  result.inliers = RefinePose(camera, observations, options.refiner, &T_b_a, &inliers);
  result.inlier_ratio = static_cast<double>(result.inliers) / result.matches;
  for (size_t i = 0; i < matches.size(); ++i) {
    if (inliers[i]) result.inlier_matches.emplace_back(matches[i].first, matches[i].second);
  }
  result.T_a_b = T_b_a.inverse();
  if (result.inliers < options.min_inliers) {
    result.rejection = LoopRejection::kFewInliers;
  } else if (result.inlier_ratio < options.min_inlier_ratio) {
    result.rejection = LoopRejection::kLowInlierRatio;
  } else {
    const PoseDifference drift = DifferenceOf(odometry_T_a_b, result.T_a_b);
    const double max_deg =
        options.max_rotation_drift_deg + options.rotation_drift_deg_per_100m * path_m / 100.0;
    if (drift.meters > DriftRadius(options, path_m) || drift.degrees > max_deg) {
      result.rejection = LoopRejection::kOdometryDisagrees;
    }
  }
  return result;
}

}  // namespace stereovo
