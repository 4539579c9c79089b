#include "support/street_drive.h"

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

StreetDrive RenderStreetDrive(int frames, uint32_t seed) {
  StreetDrive d;
  d.camera = HalfKittiCamera();
  d.truth = GenerateSyntheticTrajectory(frames, seed);
  SyntheticWorldOptions world_options;
  world_options.seed = seed;
  world_options.moving_objects = 0;
  const SyntheticWorld world = SyntheticWorld::AlongPath(d.truth, world_options);
  for (int i = 0; i < frames; ++i) {
    const StereoImages images = RenderStereoPair(world, d.camera, d.truth[i], i);
    StereoFrame frame;
    frame.index = i;
    frame.timestamp = world.frame_interval() * i;
    frame.left = images.left;
    frame.right = images.right;
    d.frames.push_back(frame);
  }
  return d;
}

}  // namespace stereovo::test
