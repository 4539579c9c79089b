#pragma once

#include "frontend/map_matcher.h"
#include "frontend/pnp_ransac.h"
#include "frontend/pose_refiner.h"

namespace stereovo {

// Loop closure in the offline refinement (ba with refine); config keys "loops.<name>". Off by
// default: without it nothing changes. A loop is a pair of keyframes far apart in the drive that
// see the same place: proposed by the refined odometry's positions (within the drift bound),
// verified geometrically, accepted only when a neighbouring pair agrees, then closed by an SE(3)
// pose graph over the keyframes (backend/loop_closer.h).
struct LoopOptions {
  bool enable = false;

  // Candidates: keyframe b (the newer) and an older keyframe a with at least min_path_m of path
  // driven between them, whose refined positions lie within min_radius_m + drift_percent % of
  // that path (at most max_radius_m), and whose optical axes differ by at most
  // max_view_angle_deg (the rig looks forward: places revisited in the opposite direction are
  // not proposed). The nearest candidates_per_keyframe are verified.
  double min_path_m = 50.0;
  double min_radius_m = 3.0;
  double drift_percent = 1.0;
  double max_radius_m = 30.0;
  double max_view_angle_deg = 30.0;
  int candidates_per_keyframe = 2;

  // Kept per keyframe for verification: its strongest features with depth.
  int max_features = 600;

  // Verification: descriptor matches of b's features to a's stereo points (ratio test, mutual),
  // P3P RANSAC, the robust pose refinement with the stereo residual; accepted with at least
  // min_inliers inliers (fewer leave the relative pose off by up to 0.8 m on the 4541-frame
  // replay: docs/measurements.md, "Loop closure") that are at least min_inlier_ratio of the
  // matches, and a relative pose within the drift bound of the odometry's (the same radius;
  // rotation within max_rotation_drift_deg + rotation_drift_deg_per_100m per 100 m of path).
  MatcherOptions matcher{/*ratio=*/0.8, /*max_hamming=*/64, /*max_l2=*/300.0,
                         /*cross_check=*/true};
  PnpRansacOptions ransac{/*max_iterations=*/300, /*confidence=*/0.999,
                          /*reprojection_threshold_px=*/2.0, /*min_inliers=*/20};
  PoseRefinerOptions refiner;
  int min_inliers = 100;
  double min_inlier_ratio = 0.3;
  double max_rotation_drift_deg = 2.0;
  double rotation_drift_deg_per_100m = 0.5;

  // Agreement: a verified pair (a, b) is accepted only when a verified pair (a', b') with
  // 0 < |b' - b| <= neighbour_keyframes predicts the same relative pose through the odometry
  // between a and a' and between b and b' (within agreement_m and agreement_deg).
  int neighbour_keyframes = 3;
  double agreement_m = 0.3;
  double agreement_deg = 1.0;

  // Pose graph: odometry edges between consecutive keyframes with standard deviations
  // odometry_sigma_m + odometry_sigma_ratio * step length and odometry_sigma_deg; loop edges
  // with loop_sigma_m and loop_sigma_deg under a Cauchy loss of scale loop_loss_scale (whitened).
  // The odometry's sigmas allow for drift well beyond the replays' (docs/measurements.md, "Loop
  // closure"): a chain held tighter than its drift leaves the misclosure to the loop edges, and
  // the robust solve then lets correct loops go.
  double odometry_sigma_m = 0.002;
  double odometry_sigma_ratio = 0.002;
  double odometry_sigma_deg = 0.01;
  double loop_sigma_m = 0.05;
  double loop_sigma_deg = 0.1;
  double loop_loss_scale = 2.0;
  int pose_graph_iterations = 100;

  // After the pose graph, the batch refinement runs once more over the whole drive, from the
  // graph's poses, with each loop's inlier matches as landmarks observed by both keyframes
  // (BlockRefinement::Guide). Off by default: it keeps every observation of the run in memory
  // for that (the 4541-frame replay: 0.9 GB against 0.6) and takes as long as the first pass
  // again, for a few per cent of t_err (docs/measurements.md, "Loop closure").
  bool refine = false;
  // Free keyframes per block of that pass (its overlap is backend.batch.block_overlap); 0: one
  // problem over the whole run, whose memory grows with the drive.
  int refine_block_keyframes = 150;

  void Validate() const;  // throws OptionError naming the first bad field
};

}  // namespace stereovo
