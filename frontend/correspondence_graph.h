#pragma once

#include <vector>

#include <Eigen/Core>

namespace stereovo {

// Consistency check on candidate 3D-3D matches (Howard 2008): nodes are candidate matches, an
// edge joins two matches whose 3D distance is preserved between the two frames, and a rigid
// motion maps all members of a clique consistently.
//
// The tolerance of an edge grows with the depth uncertainty of both points:
//   |d_a - d_b| <= abs_tolerance + rel_tolerance * (z_a^2 + z_b^2), summed over both frames,
// which follows sigma_z = z^2 / (f b) * sigma_d.
struct CliqueOptions {
  double abs_tolerance_m = 0.05;
  double depth_tolerance_per_m2 = 0.002;  // (sigma_d / (f b)) times a confidence factor
  int max_nodes = 600;                    // candidates beyond this (the farthest) are dropped
};

// Returns the sorted indices of a large clique, grown greedily (not necessarily the maximum
// one): it starts from the node of highest degree, then repeatedly adds, among the nodes
// adjacent to every member, the one adjacent to the most of the others (the lowest index on a
// tie), until none is left. O(n^2) in the number of nodes.
std::vector<int> GreedyConsistentClique(const std::vector<Eigen::Vector3d>& points_a,
                                        const std::vector<Eigen::Vector3d>& points_b,
                                        const CliqueOptions& options);

}  // namespace stereovo
