#include "synth/options.h"

#include <string>

#include "core/util/error.h"

namespace stereovo {

namespace {

struct UsedField {
  const char* key;
  double value, default_value;
};

// A field the format does not read must keep its default: a key of the other format in a
// configuration is reported, not silently ignored.
void RejectChanged(std::initializer_list<UsedField> fields, const std::string& why) {
  for (const UsedField& f : fields) {
    if (f.value != f.default_value) ThrowConfigError(f.key, why);
  }
}

// The scene keys: those of the other scene must keep their defaults.
void ValidateScene(const SyntheticSequenceOptions& o) {
  if (o.scene == SyntheticSceneKind::kStreet) {
    const HighwayOptions h;
    RejectChanged(
        {{"synth.lanes", static_cast<double>(o.highway.lanes), static_cast<double>(h.lanes)},
         {"synth.traffic_per_km", o.highway.traffic_per_km, h.traffic_per_km},
         {"synth.lane_width", o.highway.lane_width, h.lane_width},
         {"synth.ramp_radius", o.highway.ramp_radius, h.ramp_radius}},
        "applies to --scene highway only");
    return;
  }
  if (o.format != SyntheticFormat::kKitti) {
    ThrowConfigError("synth.scene", std::string(ToName(o.scene)) +
                                        " applies to --format kitti only (the euroc format "
                                        "flies through a courtyard or replays along a street)");
  }
  const SyntheticWorldOptions w;
  RejectChanged(
      {{"synth.moving_objects", static_cast<double>(o.world.moving_objects),
        static_cast<double>(w.moving_objects)},
       {"synth.road_extension", o.world.road_extension, w.road_extension},
       {"synth.object_clearance", o.world.object_clearance, w.object_clearance},
       {"synth.building_probability", o.world.building_probability, w.building_probability},
       {"synth.parked_car_probability", o.world.parked_car_probability, w.parked_car_probability},
       {"synth.margin", o.world.grid.margin, w.grid.margin}},
      "applies to --scene street only (the highway has synth.lanes and synth.traffic_per_km)");
}

}  // namespace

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

std::string SyntheticSequenceOptions::SequenceName() const {
  if (!name.empty()) return name;
  return format == SyntheticFormat::kEuroc ? "synthetic_euroc" : "00";
}

void SyntheticEurocOptions::Validate() const {
  rig.Validate();
  courtyard.Validate();
  flight.Validate();
  if (!(clearance >= 0.2 && clearance < 10.0)) {
    ThrowConfigError("synth.clearance", "must be within [0.2, 10) m");
  }
}

void SyntheticSequenceOptions::Validate() const {
  if (frames == 0 || frames < -1) {
    ThrowConfigError("synth.frames", "must be at least 1, got " + std::to_string(frames));
  }
  if (name.find('/') != std::string::npos || name == "." || name == "..") {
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
  right_error.Validate(camera);
  if (format != SyntheticFormat::kKitti) {
    const RightCameraError& r = right_error;
    RejectChanged({{"synth.right_cx_offset", r.cx_offset_px, 0.0},
                   {"synth.right_cy_offset", r.cy_offset_px, 0.0},
                   {"synth.right_rotation_x_deg", r.rotation_x_deg, 0.0},
                   {"synth.right_rotation_y_deg", r.rotation_y_deg, 0.0},
                   {"synth.right_rotation_z_deg", r.rotation_z_deg, 0.0},
                   {"synth.baseline_error_m", r.baseline_error_m, 0.0}},
                  "calibration errors are rendered for --format kitti only (the euroc format "
                  "takes synth.right_time_offset_ms)");
    if (image.antialias_samples != 1) {
      ThrowConfigError("synth.antialias_samples", "applies to --format kitti only");
    }
  }
  world.Validate();
  image.Validate();
  trajectory.Validate();
  euroc.Validate();
  highway.Validate();
  ValidateScene(*this);

  if (format == SyntheticFormat::kKitti) {
    const SyntheticEurocOptions d;
    RejectChanged({{"synth.courtyard_width", euroc.courtyard.width, d.courtyard.width},
                   {"synth.courtyard_depth", euroc.courtyard.depth, d.courtyard.depth},
                   {"synth.flight_speed", euroc.flight.speed, d.flight.speed},
                   {"synth.flight_height", euroc.flight.height, d.flight.height}},
                  "applies to the euroc format only");
    if (euroc.distortion != SyntheticDistortion::kRadtan) {
      throw InputError("--distortion applies to --format euroc only");
    }
    return;
  }
  const StereoCamera c = DefaultCamera();
  const std::string rig = "does not apply to the euroc format (its rig is EuRoC's)";
  RejectChanged(
      {{"synth.width", static_cast<double>(camera.width), static_cast<double>(c.width)},
       {"synth.height", static_cast<double>(camera.height), static_cast<double>(c.height)},
       {"synth.fx", camera.fx, c.fx},
       {"synth.fy", camera.fy, c.fy},
       {"synth.cx", camera.cx, c.cx},
       {"synth.cy", camera.cy, c.cy},
       {"synth.baseline", camera.baseline, c.baseline}},
      rig);
  const SyntheticTrajectoryOptions t;
  RejectChanged({{"synth.min_speed", trajectory.min_speed, t.min_speed},
                 {"synth.max_speed", trajectory.max_speed, t.max_speed},
                 {"synth.turn_speed", trajectory.turn_speed, t.turn_speed},
                 {"synth.min_turn_radius", trajectory.min_turn_radius, t.min_turn_radius},
                 {"synth.max_turn_radius", trajectory.max_turn_radius, t.max_turn_radius},
                 {"synth.min_straight", trajectory.min_straight, t.min_straight},
                 {"synth.max_straight", trajectory.max_straight, t.max_straight},
                 {"synth.slope", trajectory.slope, t.slope}},
                "the street drive does not apply to the euroc format (it flies "
                "synth.flight_speed through a courtyard, or replays --trajectory)");
  if (!trajectory_path.empty()) {
    RejectChanged({{"synth.courtyard_width", euroc.courtyard.width, CourtyardOptions().width},
                   {"synth.courtyard_depth", euroc.courtyard.depth, CourtyardOptions().depth},
                   {"synth.flight_speed", euroc.flight.speed, FlightTrajectoryOptions().speed},
                   {"synth.flight_height", euroc.flight.height, FlightTrajectoryOptions().height}},
                  "does not apply to a replayed trajectory (the street is laid out along it)");
    return;
  }
  const SyntheticWorldOptions w;
  RejectChanged(
      {{"synth.camera_height", world.camera_height, w.camera_height},
       {"synth.moving_objects", static_cast<double>(world.moving_objects),
        static_cast<double>(w.moving_objects)},
       {"synth.road_extension", world.road_extension, w.road_extension},
       {"synth.object_clearance", world.object_clearance, w.object_clearance},
       {"synth.building_probability", world.building_probability, w.building_probability},
       {"synth.parked_car_probability", world.parked_car_probability, w.parked_car_probability},
       {"synth.cell_size", world.grid.cell_size, w.grid.cell_size},
       {"synth.margin", world.grid.margin, w.grid.margin}},
      "the street does not apply to the euroc format's courtyard (only with "
      "--trajectory)");
}

}  // namespace stereovo
