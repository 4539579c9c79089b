#pragma once

#include <cstdint>
#include <string>

#include "core/geometry/camera.h"
#include "core/synth/renderer.h"
#include "core/synth/trajectory.h"
#include "core/synth/world.h"

namespace stereovo {

// Everything that defines a synthetic sequence. Same options (and seed) => bit-identical output.
struct SyntheticSequenceOptions {
  static constexpr int kDefaultFrames = 300;
  // Frames to render; -1: kDefaultFrames, or the whole trajectory file when one is given.
  int frames = -1;
  std::string name = "00";      // sequence folder name (and poses/NAME.txt)
  std::string trajectory_path;  // KITTI pose file to replay; empty: built-in drive
  // synth.png_compression, 0..9: zlib's compression level of the PNGs (EncodePng): 0 stores
  // them (no filtering, no compression, 468 KB per 1241x376 frame), 1 is the fastest (263 KB),
  // 4 to 9 give 226-228 KB on these noisy frames at 2 to 5 times the time of 1.
  int png_compression = 1;
  StereoCamera camera = DefaultCamera();
  SyntheticWorldOptions world;  // world.seed is the seed of everything
  SyntheticImageOptions image;
  SyntheticTrajectoryOptions trajectory;

  // KITTI 00-like: 1241x376, f = 718.856, principal point (607.1928, 185.2157), b = 0.54 m.
  static StereoCamera DefaultCamera();
  // Throws InputError naming the key of the bad field.
  void Validate() const;
};

}  // namespace stereovo
