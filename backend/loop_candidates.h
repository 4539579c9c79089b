#pragma once

#include <vector>

#include "backend/loop_options.h"
#include "core/geometry/se3.h"

namespace stereovo {

// A pair of keyframes that may see the same place: b the newer, a the older.
struct LoopCandidate {
  int a = 0;
  int b = 0;
  double distance_m = 0.0;  // between their odometry positions
  double path_m = 0.0;      // driven from a to b
};

// The path driven up to each keyframe (0 for the first), along the keyframe positions.
std::vector<double> PathLengths(const std::vector<Pose>& T_w_c);

// The radius within which the odometry puts b's position when it is a's place: min_radius_m plus
// drift_percent % of the path driven between them, at most max_radius_m.
double DriftRadius(const LoopOptions& options, double path_m);

// For each keyframe b, the options.candidates_per_keyframe nearest older keyframes a (by odometry
// position; ties: the older first) with at least min_path_m of path between them, within the
// drift radius and with optical axes within max_view_angle_deg. Ordered by b, then distance.
std::vector<LoopCandidate> FindLoopCandidates(const std::vector<Pose>& T_w_c,
                                              const LoopOptions& options);

}  // namespace stereovo
