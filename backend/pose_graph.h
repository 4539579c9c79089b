#pragma once

#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// A relative pose measurement between two nodes: T_a_b maps b's frame into a's. Whitened by the
// standard deviations of its translation (m) and rotation (rad, small-angle); a robust edge is
// under the graph's Cauchy loss.
struct PoseGraphEdge {
  int a = 0;
  int b = 0;
  Pose T_a_b = Pose::Identity();
  double sigma_m = 1.0;
  double sigma_rad = 1.0;
  bool robust = false;
};

struct PoseGraphSummary {
  bool usable = false;        // a finite solution, written to the poses
  int iterations = 0;         // of both solves
  double initial_cost = 0.0;  // of the first solve
  double final_cost = 0.0;    // of the second (robust) solve
  double seconds = 0.0;
};

// Optimizes the poses T_w_c of the nodes (in place) so that they agree with the edges: a Ceres
// problem over a unit quaternion and a translation per node, sparse normal Cholesky, one thread
// (bit-reproducible). Nodes marked `fixed` (at least one: the gauge) keep their poses. Two
// solves: every edge squared first, then from there with the robust edges under the Cauchy loss.
// (A loop edge starts with the whole drift of its loop as residual, tens of sigmas: under the
// loss from the start it would barely pull. Once the loops have closed, one that disagrees with
// the others stands out and the second solve lets it go.) On failure the poses are left
// unchanged.
PoseGraphSummary OptimizePoseGraph(const std::vector<PoseGraphEdge>& edges,
                                   const std::vector<bool>& fixed, double loss_scale,
                                   int max_iterations, std::vector<Pose>* T_w_c);

}  // namespace stereovo
