#include "frontend/frontend.h"

#include <algorithm>
#include <cmath>
#include <future>

#include "core/util/error.h"
#include "core/util/thread_attributes.h"
#include "frontend/rigid_alignment.h"

namespace stereovo {

void AssociationOptions::Validate() const {
  if (!(search_radius_px > 0.0 && search_radius_px <= 500.0)) {
    ThrowOptionError(&search_radius_px, "must be in (0, 500]");
  }
  if (!(wide_search_radius_px >= search_radius_px && wide_search_radius_px <= 2000.0)) {
    ThrowOptionError(&wide_search_radius_px, "must be >= {other} and <= 2000", &search_radius_px);
  }
  if (min_guided_matches < 0 || min_guided_matches > 10000) {
    ThrowOptionError(&min_guided_matches, "must be in [0, 10000]");
  }
  if (!(rematch_radius_px >= 0.0 && rematch_radius_px <= 500.0)) {
    ThrowOptionError(&rematch_radius_px, "must be in [0, 500] (0: off)");
  }
  if (!(matcher.ratio > 0.0 && matcher.ratio <= 1.0)) {
    ThrowOptionError(&matcher.ratio, "must be in (0, 1]");
  }
  if (matcher.max_hamming < 1 || matcher.max_hamming > 256) {
    ThrowOptionError(&matcher.max_hamming, "must be in [1, 256]");
  }
  if (!(matcher.max_l2 > 0.0)) ThrowOptionError(&matcher.max_l2, "must be positive");
  if (!(clique.abs_tolerance_m > 0.0 && clique.abs_tolerance_m < 10.0)) {
    ThrowOptionError(&clique.abs_tolerance_m, "must be in (0, 10)");
  }
  if (!(clique.depth_tolerance_per_m2 >= 0.0 && clique.depth_tolerance_per_m2 < 1.0)) {
    ThrowOptionError(&clique.depth_tolerance_per_m2, "must be in [0, 1)");
  }
  if (clique.max_nodes < 10 || clique.max_nodes > 5000) {
    ThrowOptionError(&clique.max_nodes, "must be in [10, 5000]");
  }
}

void MotionOptions::Validate() const {
  if (min_inliers < 4 || min_inliers > 1000) ThrowOptionError(&min_inliers, "must be in [4, 1000]");
  if (ransac.max_iterations < 1 || ransac.max_iterations > 100000) {
    ThrowOptionError(&ransac.max_iterations, "must be in [1, 100000]");
  }
  if (!(ransac.reprojection_threshold_px > 0.0 && ransac.reprojection_threshold_px <= 50.0)) {
    ThrowOptionError(&ransac.reprojection_threshold_px, "must be in (0, 50]");
  }
  if (refiner.rounds < 1 || refiner.rounds > 20) {
    ThrowOptionError(&refiner.rounds, "must be in [1, 20]");
  }
  if (refiner.iterations < 1 || refiner.iterations > 100) {
    ThrowOptionError(&refiner.iterations, "must be in [1, 100]");
  }
}

void FrontendOptions::Validate() const {
  features.Validate();
  stereo.Validate();
  association.Validate();
  motion.Validate();
  if (threads < 1 || threads > 2) ThrowOptionError(&threads, "must be 1 or 2");
}

Frontend::Frontend(const StereoCamera& camera, const FrontendOptions& options)
    : camera_(camera),
      options_(options),
      extractor_(options.features),
      stereo_(camera, options.stereo, options.features.binary()) {
  options_.Validate();
  // Settings that follow motion.*: the refiner's degrees of freedom, and RANSAC never asking
  // for more inliers than the frame needs.
  options_.motion.refiner.planar = options_.motion.planar;
  options_.motion.ransac.min_inliers =
      std::min(options_.motion.ransac.min_inliers, options_.motion.min_inliers);
}

double Frontend::Sigma(int octave) const {
  return std::pow(options_.features.scale_factor, std::max(0, octave));
}

StereoFeatures Frontend::Extract(const StereoFrame& frame, StageTimes* times) const {
  Stopwatch watch;
  FeatureSet left, right;
  const bool need_right = options_.stereo.method == StereoMethod::kSparse;
  if (options_.threads > 1 && need_right) {
    auto right_job = std::async(std::launch::async, [&] {
      NameCurrentThread("extract-right");
      return extractor_.Extract(frame.right, CameraSide::kRight);
    });
    left = extractor_.Extract(frame.left, CameraSide::kLeft);
    right = right_job.get();
  } else {
    left = extractor_.Extract(frame.left, CameraSide::kLeft);
    if (need_right) right = extractor_.Extract(frame.right, CameraSide::kRight);
  }
  if (times) times->Add("detect", watch.ElapsedMs());
  watch.Restart();
  StereoFeatures out = stereo_.Match(frame.left, frame.right, std::move(left), right);
  out.timestamp = frame.timestamp;
  if (times) times->Add("stereo", watch.ElapsedMs());
  return out;
}

std::vector<Match> Frontend::Associate(const StereoFeatures& current,
                                       const std::vector<MapPoint>& map,
                                       const Pose& predicted) const {
  const AssociationOptions& a = options_.association;
  std::vector<Match> matches =
      MatchByProjection(camera_, map, predicted, current, a.search_radius_px, a.matcher);
  if (static_cast<int>(matches.size()) >= a.min_guided_matches) return matches;
  std::vector<Match> wide =
      MatchByProjection(camera_, map, predicted, current, a.wide_search_radius_px, a.matcher);
  if (static_cast<int>(wide.size()) >= a.min_guided_matches) return wide;
  // The prediction is unusable (sharp turn, dropped frames): match descriptors globally.
  std::vector<Match> global = MatchByDescriptor(map, current, a.matcher);
  return global.size() > wide.size() ? global : wide;
}

std::vector<Match> Frontend::CheckConsistency(const StereoFeatures& current,
                                              const std::vector<MapPoint>& map,
                                              const Pose& predicted,
                                              const std::vector<Match>& matches) const {
  // Only matches with a stereo point in the current frame take part in the 3D graph; the
  // rest are left for RANSAC to judge.
  std::vector<Eigen::Vector3d> a, b;
  std::vector<int> with_depth;
  std::vector<Match> out;
  for (size_t k = 0; k < matches.size(); ++k) {
    const int f = matches[k].second;
    if (current.HasDepth(f)) {
      // World points moved into the predicted camera frame: distances are unchanged, and the
      // depth for the tolerance is the one the map point would have here.
      a.push_back(predicted * map[matches[k].first].p_w);
      b.push_back(current.points[f]);
      with_depth.push_back(static_cast<int>(k));
    } else if (options_.association.consistency == Consistency::kBoth) {
      out.push_back(matches[k]);
    }
  }
  if (with_depth.size() < 8) return matches;
  for (int k : GreedyConsistentClique(a, b, options_.association.clique)) {
    out.push_back(matches[with_depth[k]]);
  }
  std::sort(out.begin(), out.end());
  return out;
}

bool Frontend::AlignmentHypothesis(const StereoFeatures& current, const std::vector<MapPoint>& map,
                                   const std::vector<Match>& matches, uint64_t seed, Pose* initial,
                                   std::vector<bool>* inlier) const {
  std::vector<Eigen::Vector3d> a, b;
  std::vector<int> idx;
  for (size_t k = 0; k < matches.size(); ++k) {
    if (!current.HasDepth(matches[k].second)) continue;
    a.push_back(map[matches[k].first].p_w);
    b.push_back(current.points[matches[k].second]);
    idx.push_back(static_cast<int>(k));
  }
  AlignmentRansacOptions ao;
  ao.min_inliers = options_.motion.min_inliers;
  std::vector<bool> sub;
  if (!AlignPointsRansac(a, b, ao, seed, initial, &sub)) return false;
  // Matches without depth are judged by the refiner, starting as inliers.
  inlier->assign(matches.size(), true);
  for (size_t j = 0; j < idx.size(); ++j) (*inlier)[idx[j]] = sub[j];
  return true;
}

bool Frontend::PnpHypothesis(const StereoFeatures& current, const std::vector<MapPoint>& map,
                             const std::vector<Match>& matches, const Pose& predicted,
                             uint64_t seed, Pose* initial, std::vector<bool>* inlier) const {
  std::vector<Eigen::Vector3d> p_w;
  std::vector<Eigen::Vector2d> uv;
  std::vector<double> sigma;
  for (const Match& m : matches) {
    const cv::KeyPoint& kp = current.left.keypoints[m.second];
    p_w.push_back(map[m.first].p_w);
    uv.emplace_back(kp.pt.x, kp.pt.y);
    sigma.push_back(Sigma(kp.octave));
  }
  const PnpResult pnp =
      SolvePnpRansac(camera_, p_w, uv, sigma, options_.motion.ransac, seed, &predicted);
  if (!pnp.ok) return false;
  *initial = pnp.T_c_w;
  *inlier = pnp.inliers;
  return true;
}

std::vector<PoseObservation> Frontend::PoseObservations(const StereoFeatures& current,
                                                        const std::vector<MapPoint>& map,
                                                        const std::vector<Match>& chosen) const {
  std::vector<PoseObservation> obs;
  obs.reserve(chosen.size());
  for (const Match& m : chosen) {
    const int f = m.second;
    const cv::KeyPoint& kp = current.left.keypoints[f];
    PoseObservation o;
    o.p_w = map[m.first].p_w;
    o.uv = Eigen::Vector2d(kp.pt.x, kp.pt.y);
    o.u_right = current.HasDepth(f) ? current.u_right[f] : -1.0;
    o.sigma_px = Sigma(kp.octave);
    obs.push_back(o);
  }
  return obs;
}

Frontend::RefinedPose Frontend::RefineInliers(const StereoFeatures& current,
                                              const std::vector<MapPoint>& map, const Pose& initial,
                                              const std::vector<Match>& matches,
                                              const std::vector<bool>& inlier) const {
  RefinedPose refined;
  for (size_t k = 0; k < matches.size(); ++k) {
    if (inlier[k]) refined.used.push_back(matches[k]);
  }
  refined.T_c_w = initial;
  refined.count = RefinePose(camera_, PoseObservations(current, map, refined.used),
                             options_.motion.refiner, &refined.T_c_w, &refined.inlier);
  return refined;
}

void Frontend::Rematch(const StereoFeatures& current, const std::vector<MapPoint>& map,
                       RefinedPose* refined) const {
  const AssociationOptions& a = options_.association;
  std::vector<Match> again =
      MatchByProjection(camera_, map, refined->T_c_w, current, a.rematch_radius_px, a.matcher);
  if (again.size() <= refined->used.size()) return;
  Pose T_again = refined->T_c_w;
  std::vector<bool> again_inlier;
  const int n = RefinePose(camera_, PoseObservations(current, map, again), options_.motion.refiner,
                           &T_again, &again_inlier);
  if (n <= refined->count) return;
  refined->count = n;
  refined->T_c_w = T_again;
  refined->used = std::move(again);
  refined->inlier = std::move(again_inlier);
}

TrackingResult Frontend::Track(const StereoFeatures& current, const std::vector<MapPoint>& map,
                               const Pose& predicted, uint64_t seed, StageTimes* times) const {
  TrackingResult result;
  Stopwatch watch;
  std::vector<Match> matches = Associate(current, map, predicted);
  result.candidates = static_cast<int>(matches.size());
  if (options_.association.consistency != Consistency::kRansac && !matches.empty()) {
    matches = CheckConsistency(current, map, predicted, matches);
  }
  result.consistent = static_cast<int>(matches.size());
  if (times) times->Add("associate", watch.ElapsedMs());
  watch.Restart();
  const MotionOptions& motion = options_.motion;
  if (static_cast<int>(matches.size()) < motion.min_inliers) {
    result.failure = "too few matches (" + std::to_string(matches.size()) + ")";
    if (times) times->Add("pose", watch.ElapsedMs());
    return result;
  }

  // Initial guess and inlier set, then a motion-only refinement on the inliers (with the
  // right-image column where there is one).
  Pose initial = predicted;
  std::vector<bool> inlier;
  const bool ok = motion.estimator == MotionEstimator::kAlignment
                      ? AlignmentHypothesis(current, map, matches, seed, &initial, &inlier)
                      : PnpHypothesis(current, map, matches, predicted, seed, &initial, &inlier);
  if (!ok) {
    result.failure = "no consistent motion hypothesis";
    if (times) times->Add("pose", watch.ElapsedMs());
    return result;
  }
  RefinedPose refined = RefineInliers(current, map, initial, matches, inlier);
  if (refined.count >= motion.min_inliers && options_.association.rematch_radius_px > 0.0) {
    Rematch(current, map, &refined);
  }
  if (times) times->Add("pose", watch.ElapsedMs());
  if (refined.count < motion.min_inliers) {
    result.failure = "too few inliers after refinement (" + std::to_string(refined.count) + ")";
    return result;
  }
  result.ok = true;
  result.T_c_w = refined.T_c_w;
  for (size_t k = 0; k < refined.used.size(); ++k) {
    if (refined.inlier[k]) result.inlier_matches.push_back(refined.used[k]);
  }
  return result;
}

}  // namespace stereovo
