#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/se3.h"
#include "synth/courtyard.h"

namespace stereovo {

// A slow drone-like flight around a courtyard (CourtyardOptions): a closed, gently wobbling
// loop of about half the yard's size around its centre, flown at a varying speed and height,
// the camera looking roughly along the path, a little down, with slow yaw, pitch and roll
// sway. Poses are T_world_camera of cam0 (x right, y down, z forward) in the courtyard frame.
struct FlightTrajectoryOptions {
  double speed = 0.8;            // m/s, mean; varies by +-25 %
  double height = 1.4;           // m above the ground, mean; varies by +-0.2 m
  double frame_interval = 0.05;  // s (20 Hz)
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// The loop in x-z, closed (the last point is the first), every ~2 cm; a function of the seed
// and the yard only, so the world and the path agree whatever the number of frames.
std::vector<Eigen::Vector2d> FlightLoop(uint64_t seed, const CourtyardOptions& yard);

// Deterministic in (frames, seed, yard, options). Throws InputError when frames < 1.
std::vector<Pose> GenerateFlightTrajectory(int frames, uint64_t seed, const CourtyardOptions& yard,
                                           const FlightTrajectoryOptions& options = {});

}  // namespace stereovo
