#include "synth/synthetic_config.h"

#include <cstdint>
#include <string>

#include "core/config/config_reader.h"
#include "core/util/error.h"

namespace stereovo {
namespace {

void ReadSyntheticKeys(ConfigReader* config, SyntheticSequenceOptions* o) {
  config->Get("synth.scene", &o->scene);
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
  RightCameraError& r = o->right_error;
  config->Get("synth.right_cx_offset", &r.cx_offset_px);
  config->Get("synth.right_cy_offset", &r.cy_offset_px);
  config->Get("synth.right_rotation_x_deg", &r.rotation_x_deg);
  config->Get("synth.right_rotation_y_deg", &r.rotation_y_deg);
  config->Get("synth.right_rotation_z_deg", &r.rotation_z_deg);
  config->Get("synth.baseline_error_m", &r.baseline_error_m);
  config->Get("synth.right_time_offset_ms", &r.time_offset_ms);

  SyntheticImageOptions& im = o->image;
  config->Get("synth.noise_sigma", &im.noise_sigma);
  config->Get("synth.exposure_jitter", &im.exposure_jitter);
  config->Get("synth.gain_mismatch", &im.gain_mismatch);
  config->Get("synth.motion_blur", &im.motion_blur);
  config->Get("synth.motion_blur_samples", &im.motion_blur_samples);
  config->Get("synth.brightness", &im.brightness);
  config->Get("synth.threads", &im.threads);
  config->Get("synth.antialias_samples", &im.antialias_samples);

  SyntheticWorldOptions& w = o->world;
  config->Get("synth.camera_height", &w.camera_height);
  config->Get("synth.moving_objects", &w.moving_objects);
  config->Get("synth.road_extension", &w.road_extension);
  config->Get("synth.object_clearance", &w.object_clearance);
  config->Get("synth.building_probability", &w.building_probability);
  config->Get("synth.parked_car_probability", &w.parked_car_probability);
  config->Get("synth.cell_size", &w.grid.cell_size);
  config->Get("synth.margin", &w.grid.margin);

  HighwayOptions& h = o->highway;
  config->Get("synth.lanes", &h.lanes);
  config->Get("synth.traffic_per_km", &h.traffic_per_km);
  config->Get("synth.lane_width", &h.lane_width);
  config->Get("synth.ramp_radius", &h.ramp_radius);

  SyntheticTrajectoryOptions& t = o->trajectory;
  config->Get("synth.min_speed", &t.min_speed);
  config->Get("synth.max_speed", &t.max_speed);
  config->Get("synth.turn_speed", &t.turn_speed);
  config->Get("synth.min_turn_radius", &t.min_turn_radius);
  config->Get("synth.max_turn_radius", &t.max_turn_radius);
  config->Get("synth.min_straight", &t.min_straight);
  config->Get("synth.max_straight", &t.max_straight);
  config->Get("synth.slope", &t.slope);

  SyntheticEurocOptions& e = o->euroc;
  config->Get("synth.flight_speed", &e.flight.speed);
  config->Get("synth.flight_height", &e.flight.height);
  config->Get("synth.courtyard_width", &e.courtyard.width);
  config->Get("synth.courtyard_depth", &e.courtyard.depth);
}

}  // namespace

SyntheticSequenceOptions LoadSyntheticOptions(const std::string& path,
                                              const SyntheticSequenceOptions& defaults) {
  ConfigReader config = ConfigReader::FromFile(path);
  SyntheticSequenceOptions options = defaults;
  ReadSyntheticKeys(&config, &options);
  options.Validate();
  config.RejectUnknownKeys();
  return options;
}

}  // namespace stereovo
