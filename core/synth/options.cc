#include "core/synth/options.h"

#include <string>

#include "core/util/error.h"

namespace stereovo {

StereoCamera SyntheticSequenceOptions::DefaultCamera() {
  StereoCamera c;
  c.fx = 718.856;
  c.fy = 718.856;
  c.cx = 607.1928;
  c.cy = 185.2157;
  c.baseline = 0.54;
  c.width = 1241;
  c.height = 376;
  return c;
}

void SyntheticSequenceOptions::Validate() const {
  if (frames == 0 || frames < -1) {
    ThrowConfigError("synth.frames", "must be at least 1, got " + std::to_string(frames));
  }
  if (name.empty() || name.find('/') != std::string::npos || name == "." || name == "..") {
    ThrowConfigError("synth.name", "must be a plain folder name, got '" + name + "'");
  }
  if (png_compression < 0 || png_compression > 9) {
    ThrowConfigError("synth.png_compression",
                     "must be within [0, 9], got " + std::to_string(png_compression));
  }
  if (camera.width < 16 || camera.height < 16 || camera.width > 16384 || camera.height > 16384) {
    ThrowConfigError("synth.width", "image size must be within [16, 16384], got " +
                                        std::to_string(camera.width) + "x" +
                                        std::to_string(camera.height));
  }
  if (!(camera.fx > 0.0)) ThrowConfigError("synth.fx", "must be positive");
  if (!(camera.fy > 0.0)) ThrowConfigError("synth.fy", "must be positive");
  if (!(camera.baseline > 0.0)) ThrowConfigError("synth.baseline", "must be positive");
  if (!(camera.cx >= 0.0 && camera.cx < camera.width)) {
    ThrowConfigError("synth.cx", "must lie inside the image, got " + std::to_string(camera.cx));
  }
  if (!(camera.cy >= 0.0 && camera.cy < camera.height)) {
    ThrowConfigError("synth.cy", "must lie inside the image, got " + std::to_string(camera.cy));
  }
  world.Validate();
  image.Validate();
  trajectory.Validate();
}

}  // namespace stereovo
