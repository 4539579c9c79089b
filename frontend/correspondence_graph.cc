#include "frontend/correspondence_graph.h"

#include <algorithm>
#include <numeric>

namespace stereovo {

std::vector<int> GreedyConsistentClique(const std::vector<Eigen::Vector3d>& points_a,
                                        const std::vector<Eigen::Vector3d>& points_b,
                                        const CliqueOptions& options) {
  const int total = static_cast<int>(std::min(points_a.size(), points_b.size()));
  if (total == 0) return {};
  // Keep the nearest candidates when there are too many: they carry the most information.
  std::vector<int> nodes(total);
  std::iota(nodes.begin(), nodes.end(), 0);
  if (total > options.max_nodes) {
    std::stable_sort(nodes.begin(), nodes.end(),
                     [&](int i, int j) { return points_b[i].z() < points_b[j].z(); });
    nodes.resize(options.max_nodes);
    std::sort(nodes.begin(), nodes.end());
  }
  const int n = static_cast<int>(nodes.size());
  std::vector<double> tol(n);
  for (int k = 0; k < n; ++k) {
    const double za = points_a[nodes[k]].z();
    const double zb = points_b[nodes[k]].z();
    tol[k] = options.depth_tolerance_per_m2 * (za * za + zb * zb);
  }
  std::vector<unsigned char> adj(static_cast<size_t>(n) * n, 0);
  std::vector<int> degree(n, 0);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d& ai = points_a[nodes[i]];
    const Eigen::Vector3d& bi = points_b[nodes[i]];
    for (int j = i + 1; j < n; ++j) {
      const double da = (ai - points_a[nodes[j]]).norm();
      const double db = (bi - points_b[nodes[j]]).norm();
      if (std::abs(da - db) <= options.abs_tolerance_m + tol[i] + tol[j]) {
        adj[static_cast<size_t>(i) * n + j] = adj[static_cast<size_t>(j) * n + i] = 1;
        ++degree[i];
        ++degree[j];
      }
    }
  }
  // Seed with the node of highest degree, then grow: among candidates adjacent to every member,
  // take the one with the most connections to the other candidates.
  std::vector<int> clique;
  const int seed =
      static_cast<int>(std::max_element(degree.begin(), degree.end()) - degree.begin());
  clique.push_back(seed);
  std::vector<int> candidates;
  for (int j = 0; j < n; ++j) {
    if (adj[static_cast<size_t>(seed) * n + j]) candidates.push_back(j);
  }
  // links[c]: how many of the current candidates c is adjacent to, kept up to date as the
  // candidate set shrinks (O(n^2) in all instead of O(n^2) per step).
  std::vector<int> links(n, 0);
  for (int c : candidates) {
    const unsigned char* row = &adj[static_cast<size_t>(c) * n];
    for (int o : candidates) links[c] += row[o];
  }
  while (!candidates.empty()) {
    int best = candidates.front();
    for (int c : candidates) {
      if (links[c] > links[best]) best = c;
    }
    clique.push_back(best);
    const unsigned char* best_row = &adj[static_cast<size_t>(best) * n];
    std::vector<int> next;
    next.reserve(candidates.size());
    std::vector<int> removed;
    for (int c : candidates) {
      if (c != best && best_row[c]) {
        next.push_back(c);
      } else {
        removed.push_back(c);
      }
    }
    for (int r : removed) {
      const unsigned char* row = &adj[static_cast<size_t>(r) * n];
      for (int c : next) links[c] -= row[c];
    }
    candidates.swap(next);
  }
  std::vector<int> out;
  out.reserve(clique.size());
  for (int k : clique) out.push_back(nodes[k]);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace stereovo
