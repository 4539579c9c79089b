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
  double min_speed = 5.0;         // m/s (synth.min_speed)
  double max_speed = 15.0;        // m/s (synth.max_speed)
  double turn_speed = 6.0;        // m/s through the turns (synth.turn_speed)
  double min_turn_radius = 10.0;  // m (synth.min_turn_radius)
  double max_turn_radius = 20.0;  // m (synth.max_turn_radius)
  double min_straight = 50.0;     // m (synth.min_straight)
  double max_straight = 200.0;    // m (synth.max_straight)
  double slope = 0.03;            // largest grade (synth.slope)
  double frame_interval = 0.1;    // s
  // Throws InputError naming the synth.* key of the bad field.
  void Validate() const;
};

// Deterministic in (frames, seed, options). Throws InputError when frames < 1.
std::vector<Pose> GenerateSyntheticTrajectory(int frames, uint64_t seed,
                                              const SyntheticTrajectoryOptions& options = {});

}  // namespace stereovo
