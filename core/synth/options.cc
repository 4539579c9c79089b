#include "core/synth/options.h"

#include <string>

#include "core/io/config_reader.h"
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

void ReadSyntheticOptions(ConfigReader* config, SyntheticSequenceOptions* o) {
  config->Get("synth.frames", &o->frames);
  config->Get("synth.name", &o->name);
  config->Get("synth.trajectory", &o->trajectory_path);
  config->Get("synth.png_compression", &o->png_compression);
  int seed = static_cast<int>(o->world.seed);
  config->Get("synth.seed", &seed);
  if (seed < 0) ThrowConfigError("synth.seed", "must be >= 0, got " + std::to_string(seed));
  o->world.seed = static_cast<uint64_t>(seed);
  StereoCamera& c = o->camera;
  const int width = c.width, height = c.height;
  config->Get("synth.width", &c.width);
  config->Get("synth.height", &c.height);
  // A new image size moves the default principal point to its centre.
  if (c.width != width) c.cx = 0.5 * c.width;
  if (c.height != height) c.cy = 0.5 * c.height;
  config->Get("synth.fx", &c.fx);
  c.fy = c.fx;
  config->Get("synth.fy", &c.fy);
  config->Get("synth.cx", &c.cx);
  config->Get("synth.cy", &c.cy);
  config->Get("synth.baseline", &c.baseline);

  SyntheticImageOptions& im = o->image;
  config->Get("synth.noise_sigma", &im.noise_sigma);
  config->Get("synth.exposure_jitter", &im.exposure_jitter);
  config->Get("synth.gain_mismatch", &im.gain_mismatch);
  config->Get("synth.motion_blur", &im.motion_blur);
  config->Get("synth.motion_blur_samples", &im.motion_blur_samples);
  config->Get("synth.brightness", &im.brightness);
  config->Get("synth.threads", &im.threads);

  SyntheticWorldOptions& w = o->world;
  config->Get("synth.camera_height", &w.camera_height);
  config->Get("synth.moving_objects", &w.moving_objects);
  config->Get("synth.road_extension", &w.road_extension);
  config->Get("synth.object_clearance", &w.object_clearance);
  config->Get("synth.building_probability", &w.building_probability);
  config->Get("synth.parked_car_probability", &w.parked_car_probability);
  config->Get("synth.cell_size", &w.grid.cell_size);
  config->Get("synth.margin", &w.grid.margin);

  SyntheticTrajectoryOptions& t = o->trajectory;
  config->Get("synth.min_speed", &t.min_speed);
  config->Get("synth.max_speed", &t.max_speed);
  config->Get("synth.turn_speed", &t.turn_speed);
  config->Get("synth.min_turn_radius", &t.min_turn_radius);
  config->Get("synth.max_turn_radius", &t.max_turn_radius);
  config->Get("synth.min_straight", &t.min_straight);
  config->Get("synth.max_straight", &t.max_straight);
  config->Get("synth.slope", &t.slope);
  o->Validate();
}

}  // namespace stereovo
