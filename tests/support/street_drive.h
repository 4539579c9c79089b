#pragma once

// A short drive along the built-in synthetic street (synth/), rendered in memory: for the tests
// that run the whole odometry in-process.

#include <cstdint>
#include <vector>

#include "core/frame/stereo_frame.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo::test {

// KITTI's rectified camera at half resolution (620x188): the street renders in a fraction of
// the time and still gives the frontend hundreds of stereo features.
StereoCamera HalfKittiCamera();

struct StreetDrive {
  StereoCamera camera;
  std::vector<Pose> truth;  // T_w_c of every frame, the first the identity
  std::vector<StereoFrame> frames;
};

// `frames` frames of the street of `seed` (trajectory and world), without moving cars, seen by
// HalfKittiCamera().
StreetDrive RenderStreetDrive(int frames, uint32_t seed);

// `frames` frames `step_m` apart around a ring road of radius `radius_m` (turning right, level,
// from the identity), with the street of `seed` laid out along it: after one lap the drive
// passes the same places again, in the same direction.
StreetDrive RenderRingDrive(int frames, double radius_m, double step_m, uint32_t seed);

}  // namespace stereovo::test
