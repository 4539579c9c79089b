#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "synth/scene.h"
#include "synth/world.h"

namespace stereovo {

// The segments of a road's centre line in a coarse grid over x-z, to test how far a new object
// keeps from every part of the path (including where the path passes the same place again).
class PathClearance {
 public:
  explicit PathClearance(const RoadPath& path);

  // True when the footprint of `p` keeps `clearance` metres from every path segment.
  bool Clear(const ScenePrimitive& p, double clearance) const;

  // Distance in x-z from `p` to the nearest path segment, or `max_distance` when none is
  // nearer.
  double DistanceTo(const Eigen::Vector2d& p, double max_distance) const;

 private:
  static constexpr double kCell = 16.0;
  int Ix(double x) const;
  int Iz(double z) const;
  double x0_ = 0, z0_ = 0;
  int nx_ = 1, nz_ = 1;
  std::vector<std::pair<Eigen::Vector2d, Eigen::Vector2d>> segments_;
  std::vector<std::vector<size_t>> cells_;
};

}  // namespace stereovo
