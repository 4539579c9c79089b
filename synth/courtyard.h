#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "synth/world.h"

namespace stereovo {

// A walled courtyard for small rigs (EuRoC-like, 11 cm baseline), close structure in every
// direction: brick and plastered facades of 5-14 m around a gravel yard, crates, a car, a tree,
// lamp posts and planters inside. The frame: x right, y down, z forward, origin on the ground
// at the centre of the yard, the inner faces of the buildings at x = +-width / 2 and
// z = +-depth / 2.
struct CourtyardOptions {
  double width = 14.0;  // m, along x
  double depth = 10.0;  // m, along z
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// The courtyard drawn from `seed`, nothing closer than `clearance` metres (in x-z) to the
// polyline `keep_clear` (the camera path). Throws InputError for bad options.
SyntheticWorld CourtyardWorld(const CourtyardOptions& options,
                              const std::vector<Eigen::Vector2d>& keep_clear, double clearance,
                              uint64_t seed);

}  // namespace stereovo
