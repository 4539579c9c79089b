#include "support/street_drive.h"

#include <cmath>

#include "backend/loop_world.h"
#include "synth/renderer.h"
#include "synth/trajectory.h"
#include "synth/world.h"

namespace stereovo::test {

StereoCamera HalfKittiCamera() {
  StereoCamera cam;
  cam.fx = 359.428;
  cam.fy = 359.428;
  cam.cx = 303.5964;
  cam.cy = 92.6079;
  cam.baseline = 0.54;
  cam.width = 620;
  cam.height = 188;
  return cam;
}

namespace {

// Renders the drive along d->truth.
void Render(uint32_t seed, StreetDrive* d) {
  SyntheticWorldOptions world_options;
  world_options.seed = seed;
  world_options.moving_objects = 0;
  const SyntheticWorld world = SyntheticWorld::AlongPath(d->truth, world_options);
  for (size_t i = 0; i < d->truth.size(); ++i) {
    const int index = static_cast<int>(i);
    const StereoImages images = RenderStereoPair(world, d->camera, d->truth[i], index);
    StereoFrame frame;
    frame.index = index;
    frame.timestamp = world.frame_interval() * index;
    frame.left = images.left;
    frame.right = images.right;
    d->frames.push_back(frame);
  }
}

}  // namespace

StreetDrive RenderStreetDrive(int frames, uint32_t seed) {
  StreetDrive d;
  d.camera = HalfKittiCamera();
  d.truth = GenerateSyntheticTrajectory(frames, seed);
  Render(seed, &d);
  return d;
}

StreetDrive RenderRingDrive(int frames, double radius_m, double step_m, uint32_t seed) {
  StreetDrive d;
  d.camera = HalfKittiCamera();
  for (int i = 0; i < frames; ++i) {
    const double theta = step_m * i / radius_m;  // the heading, from +z towards +x
    const Pose T_w_c = CameraAt(
        Eigen::Vector3d(radius_m * (1.0 - std::cos(theta)), 0.0, radius_m * std::sin(theta)),
        theta);
    d.truth.push_back(T_w_c);
  }
  Render(seed, &d);
  return d;
}

}  // namespace stereovo::test
