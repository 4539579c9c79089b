#include "synth/synthetic_config.h"

#include <cstdint>
#include <string>

#include "core/config/config_reader.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"

namespace stereovo {
namespace {

// The key table: key(name, &field) for every synth.* key, in reading order. derive_camera() is
// called where the camera defaults that follow from the keys before it are set (see
// DeriveCameraDefaults). `Options` is SyntheticSequenceOptions, const or not.
template <typename Options, typename Key, typename DeriveCamera>
void BindSyntheticKeys(Options* o, Key&& key, DeriveCamera&& derive_camera) {
  key("synth.scene", &o->scene);
  key("synth.frames", &o->frames);
  key("synth.name", &o->name);
  key("synth.trajectory", &o->trajectory_path);
  key("synth.flatten_height", &o->flatten_height);
  key("synth.png_compression", &o->png_compression);
  key("synth.seed", &o->world.seed);

  auto& c = o->camera;
  key("synth.width", &c.width);
  key("synth.height", &c.height);
  key("synth.fx", &c.fx);
  derive_camera();
  key("synth.fy", &c.fy);
  key("synth.cx", &c.cx);
  key("synth.cy", &c.cy);
  key("synth.baseline", &c.baseline);

  auto& r = o->right_error;
  key("synth.right_cx_offset", &r.cx_offset_px);
  key("synth.right_cy_offset", &r.cy_offset_px);
  key("synth.right_rotation_x_deg", &r.rotation_x_deg);
  key("synth.right_rotation_y_deg", &r.rotation_y_deg);
  key("synth.right_rotation_z_deg", &r.rotation_z_deg);
  key("synth.baseline_error_m", &r.baseline_error_m);
  key("synth.right_time_offset_ms", &r.time_offset_ms);
  key("synth.right_field_rows_px", &r.field_rows_px);
  key("synth.right_field_columns_px", &r.field_columns_px);

  auto& im = o->image;
  key("synth.noise_sigma", &im.noise_sigma);
  key("synth.exposure_jitter", &im.exposure_jitter);
  key("synth.gain_mismatch", &im.gain_mismatch);
  key("synth.motion_blur", &im.motion_blur);
  key("synth.motion_blur_samples", &im.motion_blur_samples);
  key("synth.brightness", &im.brightness);
  key("synth.threads", &im.threads);
  key("synth.antialias_samples", &im.antialias_samples);

  auto& w = o->world;
  key("synth.camera_height", &w.camera_height);
  key("synth.moving_objects", &w.moving_objects);
  key("synth.road_extension", &w.road_extension);
  key("synth.object_clearance", &w.object_clearance);
  key("synth.building_probability", &w.building_probability);
  key("synth.parked_car_probability", &w.parked_car_probability);
  key("synth.repeat_roadside_m", &w.roadside_period);
  key("synth.cell_size", &w.grid.cell_size);
  key("synth.margin", &w.grid.margin);

  auto& h = o->highway;
  key("synth.lanes", &h.lanes);
  key("synth.traffic_per_km", &h.traffic_per_km);
  key("synth.lane_width", &h.lane_width);
  key("synth.ramp_radius", &h.ramp_radius);

  auto& t = o->trajectory;
  key("synth.min_speed", &t.min_speed);
  key("synth.max_speed", &t.max_speed);
  key("synth.turn_speed", &t.turn_speed);
  key("synth.min_turn_radius", &t.min_turn_radius);
  key("synth.max_turn_radius", &t.max_turn_radius);
  key("synth.min_straight", &t.min_straight);
  key("synth.max_straight", &t.max_straight);
  key("synth.slope", &t.slope);

  auto& e = o->euroc;
  key("synth.flight_speed", &e.flight.speed);
  key("synth.flight_height", &e.flight.height);
  key("synth.courtyard_width", &e.courtyard.width);
  key("synth.courtyard_depth", &e.courtyard.depth);
}

// The camera defaults that follow from other keys: fy is fx unless synth.fy is given, and an
// image size other than `before`'s moves the principal point to the new image's centre unless
// synth.cx / synth.cy are given (they are read after this).
void DeriveCameraDefaults(const StereoCamera& before, StereoCamera* c) {
  if (c->width != before.width) c->cx = 0.5 * c->width;
  if (c->height != before.height) c->cy = 0.5 * c->height;
  c->fy = c->fx;
}

}  // namespace

SyntheticSequenceOptions LoadSyntheticOptions(const std::string& path,
                                              const SyntheticSequenceOptions& defaults) {
  ConfigReader config = ConfigReader::FromFile(path);
  SyntheticSequenceOptions options = defaults;
  BindSyntheticKeys(
      &options, [&](const std::string& key, auto* field) { config.Get(key, field); },
      [&] { DeriveCameraDefaults(defaults.camera, &options.camera); });
  ValidateSyntheticOptions(options);
  config.RejectUnknownKeys();
  return options;
}

void ValidateSyntheticOptions(const SyntheticSequenceOptions& options) {
  try {
    options.Validate();
  } catch (const OptionError& e) {
    const std::string key = SyntheticKey(options, e.field());
    if (key.empty()) throw;
    ThrowConfigError(key, e.Message(SyntheticKey(options, e.other())));
  }
}

std::string SyntheticKey(const SyntheticSequenceOptions& options, const void* field) {
  std::string found;
  BindSyntheticKeys(
      &options,
      [&](const char* key, const void* bound) {
        if (field != nullptr && bound == field) found = key;
      },
      [] {});
  return found;
}

std::vector<std::pair<std::string, std::string>> SyntheticConfigValues(
    const SyntheticSequenceOptions& options) {
  std::vector<std::pair<std::string, std::string>> values;
  BindSyntheticKeys(
      &options,
      [&](const char* key, const auto* field) {
        values.emplace_back(key, ConfigValueText(*field));
      },
      [] {});
  return values;
}

}  // namespace stereovo
