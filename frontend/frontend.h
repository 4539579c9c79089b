#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "core/frame/stereo_frame.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/util/enum_names.h"
#include "core/util/stage_timer.h"
#include "frontend/correspondence_graph.h"
#include "frontend/feature_extractor.h"
#include "frontend/map_matcher.h"
#include "frontend/map_point.h"
#include "frontend/pnp_ransac.h"
#include "frontend/pose_refiner.h"
#include "frontend/stereo_matcher.h"

namespace stereovo {

// How candidate matches are checked before the pose estimate: ransac only | clique: the
// correspondence graph's greedy consistent clique over the matches with depth | both: the clique,
// plus the matches without depth left for RANSAC.
enum class Consistency { kRansac, kClique, kBoth };
constexpr std::array<EnumName<Consistency>, 3> EnumNames(Consistency) {
  return {{{Consistency::kRansac, "ransac"},
           {Consistency::kClique, "clique"},
           {Consistency::kBoth, "both"}}};
}

// pnp: P3P RANSAC | alignment: 3D-3D RANSAC on the stereo points; both then refined.
enum class MotionEstimator { kPnp, kAlignment };
constexpr std::array<EnumName<MotionEstimator>, 2> EnumNames(MotionEstimator) {
  return {{{MotionEstimator::kPnp, "pnp"}, {MotionEstimator::kAlignment, "alignment"}}};
}

struct AssociationOptions {
  Consistency consistency = Consistency::kBoth;
  double search_radius_px = 15.0;       // around the constant-velocity prediction
  double wide_search_radius_px = 60.0;  // retried when the narrow search finds too few
  // Below: widen, then unguided descriptor matching. A prediction far off still finds tens of
  // coarse matches on the top octaves (the radius scales with 1.2^octave), too few for a good
  // pose; 200 widens then (docs/measurements.md, "Guided matches before widening").
  int min_guided_matches = 200;
  // Then a second guided search around the map's projections with the estimated pose, in
  // px (scaled by 1.2^octave; 0: off): it recovers the matches a poor prediction missed
  // (docs/measurements.md, "Second guided search").
  double rematch_radius_px = 5.0;
  MatcherOptions matcher;
  CliqueOptions clique;

  // Both descriptor bounds are checked whatever the feature type, as the stereo ones are.
  void Validate() const;
};

struct MotionOptions {
  MotionEstimator estimator = MotionEstimator::kPnp;
  bool planar = false;  // 3 dof (x, z, yaw) for ground robots
  int min_inliers = 15;
  PnpRansacOptions ransac;
  PoseRefinerOptions refiner;

  void Validate() const;
};

struct FrontendOptions {
  FeatureOptions features;
  StereoOptions stereo;
  AssociationOptions association;
  MotionOptions motion;
  int threads = 2;  // left/right extraction in parallel; 1 gives the identical result serially

  void Validate() const;
};

struct TrackingResult {
  bool ok = false;
  Pose T_c_w = Pose::Identity();
  std::vector<Match> inlier_matches;  // map point index -> current feature index
  int candidates = 0;                 // matches before the consistency check
  int consistent = 0;                 // after the clique check (== candidates without it)
  std::string failure;                // why tracking failed, when !ok
};

// The frontend: features, stereo matching, triangulation, association with a set of map points
// and the initial pose estimate. Stateless between frames; the caller keeps the map.
class Frontend {
 public:
  Frontend(const StereoCamera& camera, const FrontendOptions& options);

  // Detects and describes features in both images, matches them along the rows and
  // triangulates. Times "detect" and "stereo" into `times` when given.
  StereoFeatures Extract(const StereoFrame& frame, StageTimes* times = nullptr) const;

  // Estimates T_c_w of the current frame against `map`, starting from `predicted`.
  TrackingResult Track(const StereoFeatures& current, const std::vector<MapPoint>& map,
                       const Pose& predicted, uint64_t seed, StageTimes* times = nullptr) const;

  const FrontendOptions& options() const { return options_; }
  const StereoCamera& camera() const { return camera_; }
  // Pixel noise of a keypoint at `octave`, for whitening.
  double Sigma(int octave) const;

 private:
  std::vector<Match> Associate(const StereoFeatures& current, const std::vector<MapPoint>& map,
                               const Pose& predicted) const;
  std::vector<Match> CheckConsistency(const StereoFeatures& current,
                                      const std::vector<MapPoint>& map, const Pose& predicted,
                                      const std::vector<Match>& matches) const;

  // The pose a motion estimator finds for `matches` and its inliers, written to *initial and
  // *inlier (one per match); false when it finds none. Alignment: 3D-3D RANSAC on the matches
  // with depth (the others start as inliers); Pnp: P3P RANSAC, guided by `predicted`.
  bool AlignmentHypothesis(const StereoFeatures& current, const std::vector<MapPoint>& map,
                           const std::vector<Match>& matches, uint64_t seed, Pose* initial,
                           std::vector<bool>* inlier) const;
  bool PnpHypothesis(const StereoFeatures& current, const std::vector<MapPoint>& map,
                     const std::vector<Match>& matches, const Pose& predicted, uint64_t seed,
                     Pose* initial, std::vector<bool>* inlier) const;

  // A motion-only refinement: the matches it used, its pose and per used match an inlier flag.
  struct RefinedPose {
    Pose T_c_w = Pose::Identity();
    std::vector<Match> used;
    std::vector<bool> inlier;
    int count = 0;  // inliers
  };
  // The refiner's observations of `chosen`: pixel, right column where stereo, octave's sigma.
  std::vector<PoseObservation> PoseObservations(const StereoFeatures& current,
                                                const std::vector<MapPoint>& map,
                                                const std::vector<Match>& chosen) const;
  // Refines `initial` on the matches flagged in `inlier`.
  RefinedPose RefineInliers(const StereoFeatures& current, const std::vector<MapPoint>& map,
                            const Pose& initial, const std::vector<Match>& matches,
                            const std::vector<bool>& inlier) const;
  // Matches the map again, projected with the refined pose within association.rematch_radius_px:
  // a poor prediction (a sharp turn) misses matches or finds wrong ones, the refined pose does
  // not (docs/measurements.md, "Second guided search"). Keeps the one with more inliers.
  void Rematch(const StereoFeatures& current, const std::vector<MapPoint>& map,
               RefinedPose* refined) const;

  StereoCamera camera_;
  FrontendOptions options_;
  FeatureExtractor extractor_;
  StereoMatcher stereo_;
};

}  // namespace stereovo
