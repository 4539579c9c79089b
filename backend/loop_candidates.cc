#include "backend/loop_candidates.h"

#include <algorithm>
#include <cmath>

namespace stereovo {

std::vector<double> PathLengths(const std::vector<Pose>& T_w_c) {
  std::vector<double> path(T_w_c.size(), 0.0);
  for (size_t k = 1; k < T_w_c.size(); ++k) {
    path[k] = path[k - 1] + (T_w_c[k].translation() - T_w_c[k - 1].translation()).norm();
  }
  return path;
}

double DriftRadius(const LoopOptions& options, double path_m) {
  return std::min(options.max_radius_m,
                  options.min_radius_m + options.drift_percent / 100.0 * path_m);
}

std::vector<LoopCandidate> FindLoopCandidates(const std::vector<Pose>& T_w_c,
                                              const LoopOptions& options) {
  const std::vector<double> path = PathLengths(T_w_c);
  const double min_cos = std::cos(options.max_view_angle_deg * M_PI / 180.0);
  std::vector<LoopCandidate> out;
  std::vector<LoopCandidate> near;
  for (size_t b = 0; b < T_w_c.size(); ++b) {
    near.clear();
    const Eigen::Vector3d p_b = T_w_c[b].translation();
    const Eigen::Vector3d axis_b = T_w_c[b].linear().col(2);
    // Keyframes with enough path between: [0, a_end), path grows with the index.
    for (size_t a = 0; a < b && path[b] - path[a] >= options.min_path_m; ++a) {
      const double path_m = path[b] - path[a];
      const double distance = (p_b - T_w_c[a].translation()).norm();
      if (distance > DriftRadius(options, path_m)) continue;
      if (axis_b.dot(T_w_c[a].linear().col(2)) < min_cos) continue;
      near.push_back({static_cast<int>(a), static_cast<int>(b), distance, path_m});
    }
    const size_t keep = std::min(near.size(), static_cast<size_t>(options.candidates_per_keyframe));
    std::partial_sort(near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep), near.end(),
                      [](const LoopCandidate& x, const LoopCandidate& y) {
                        return x.distance_m != y.distance_m ? x.distance_m < y.distance_m
                                                            : x.a < y.a;
                      });
    out.insert(out.end(), near.begin(), near.begin() + static_cast<std::ptrdiff_t>(keep));
  }
  return out;
}

}  // namespace stereovo
