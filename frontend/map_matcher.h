#pragma once

#include <utility>
#include <vector>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "frontend/map_point.h"
#include "frontend/stereo_matcher.h"

namespace stereovo {

struct MatcherOptions {
  double ratio = 0.8;        // Lowe's ratio test (best / second best)
  int max_hamming = 64;      // binary descriptors
  double max_l2 = 300.0;     // SIFT
  bool cross_check = false;  // unguided matching: keep mutual best matches only
};

// A candidate correspondence: map point index -> current feature index.
using Match = std::pair<int, int>;

// Projects each map point with the predicted pose and searches current keypoints within
// `radius_px` (scaled by the octave) for the best descriptor, with the ratio test and one-to-one
// assignment (the better match keeps a feature claimed twice).
std::vector<Match> MatchByProjection(const StereoCamera& camera, const std::vector<MapPoint>& map,
                                     const Pose& T_c_w, const StereoFeatures& current,
                                     double radius_px, const MatcherOptions& options);

// Brute-force k-NN (k = 2) descriptor matching with Lowe's ratio test, optionally mutual.
std::vector<Match> MatchByDescriptor(const std::vector<MapPoint>& map,
                                     const StereoFeatures& current, const MatcherOptions& options);

}  // namespace stereovo
