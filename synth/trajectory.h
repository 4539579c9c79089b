#pragma once

#include <cstdint>
#include <vector>

#include "core/geometry/se3.h"

namespace stereovo {

// A car-like drive: straights joined by 90-degree turns, a speed varying smoothly between the
// limits (slowing down for the turns), and gentle slopes. Poses are T_world_camera of the left
// camera at 10 Hz, world = first camera (the first pose is the identity; x right, y down,
// z forward).
struct SyntheticTrajectoryOptions {
  double min_speed = 5.0;         // m/s
  double max_speed = 15.0;        // m/s
  double turn_speed = 6.0;        // m/s through the turns
  double min_turn_radius = 10.0;  // m
  double max_turn_radius = 20.0;  // m
  double min_straight = 50.0;     // m
  double max_straight = 200.0;    // m
  double slope = 0.03;            // largest grade
  double frame_interval = 0.1;    // s
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// Deterministic in (frames, seed, options). Throws InputError when frames < 1.
std::vector<Pose> GenerateSyntheticTrajectory(int frames, uint64_t seed,
                                              const SyntheticTrajectoryOptions& options = {});

}  // namespace stereovo
