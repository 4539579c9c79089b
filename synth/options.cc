#include "synth/options.h"

#include <initializer_list>
#include <string>

#include "core/util/error.h"

namespace stereovo {

namespace {

// A field (by address) with its value and default, compared as doubles.
struct UsedField {
  const void* field;
  double value, default_value;
};

template <typename T>
UsedField Used(const T& field, const T& default_value) {
  return {&field, static_cast<double>(field), static_cast<double>(default_value)};
}

// A field the format does not read must keep its default: a key of the other format in a
// configuration is reported, not silently ignored. `other` is the field of "{other}" in `why`.
void RejectChanged(std::initializer_list<UsedField> fields, const std::string& why,
                   const void* other = nullptr) {
  for (const UsedField& f : fields) {
    if (f.value != f.default_value) ThrowOptionError(f.field, why, other);
  }
}

// The frame count, the folder name and the PNG compression.
void ValidateOutput(const SyntheticSequenceOptions& o) {
  if (o.frames == 0 || o.frames < -1) {
    ThrowOptionError(&o.frames, "must be at least 1, got " + std::to_string(o.frames));
  }
  if (o.name.find('/') != std::string::npos || o.name == "." || o.name == "..") {
    ThrowOptionError(&o.name, "must be a plain folder name, got '" + o.name + "'");
  }
  if (o.flatten_height && o.trajectory_path.empty()) {
    ThrowOptionError(&o.flatten_height, "flattens a replayed drive: it needs a trajectory file");
  }
  if (o.png_compression < 0 || o.png_compression > 9) {
    ThrowOptionError(&o.png_compression,
                     "must be within [0, 9], got " + std::to_string(o.png_compression));
  }
}

void ValidateCamera(const StereoCamera& c) {
  if (c.width < 16 || c.height < 16 || c.width > 16384 || c.height > 16384) {
    ThrowOptionError(&c.width, "image size must be within [16, 16384], got " +
                                   std::to_string(c.width) + "x" + std::to_string(c.height));
  }
  if (!(c.fx > 0.0)) ThrowOptionError(&c.fx, "must be positive");
  if (!(c.fy > 0.0)) ThrowOptionError(&c.fy, "must be positive");
  if (!(c.baseline > 0.0)) ThrowOptionError(&c.baseline, "must be positive");
  if (!(c.cx >= 0.0 && c.cx < c.width)) {
    ThrowOptionError(&c.cx, "must lie inside the image, got " + std::to_string(c.cx));
  }
  if (!(c.cy >= 0.0 && c.cy < c.height)) {
    ThrowOptionError(&c.cy, "must lie inside the image, got " + std::to_string(c.cy));
  }
}

// The euroc format renders its right camera without calibration errors or antialiasing.
void RejectKittiRendering(const SyntheticSequenceOptions& o) {
  const RightCameraError& r = o.right_error;
  RejectChanged(
      {Used(r.cx_offset_px, 0.0), Used(r.cy_offset_px, 0.0), Used(r.rotation_x_deg, 0.0),
       Used(r.rotation_y_deg, 0.0), Used(r.rotation_z_deg, 0.0), Used(r.baseline_error_m, 0.0),
       Used(r.field_rows_px, 0.0), Used(r.field_columns_px, 0.0)},
      "calibration errors are rendered for --format kitti only (the euroc format "
      "takes {other})",
      &r.time_offset_ms);
  if (o.image.antialias_samples != 1) {
    ThrowOptionError(&o.image.antialias_samples, "applies to --format kitti only");
  }
}

// The scene keys: those of the other scene must keep their defaults.
void ValidateScene(const SyntheticSequenceOptions& o) {
  if (o.scene == SyntheticSceneKind::kStreet) {
    const HighwayOptions h;
    RejectChanged(
        {Used(o.highway.lanes, h.lanes), Used(o.highway.traffic_per_km, h.traffic_per_km),
         Used(o.highway.lane_width, h.lane_width), Used(o.highway.ramp_radius, h.ramp_radius)},
        "applies to --scene highway only");
    return;
  }
  if (o.format != SyntheticFormat::kKitti) {
    ThrowOptionError(&o.scene, std::string(ToName(o.scene)) +
                                   " applies to --format kitti only (the euroc format "
                                   "flies through a courtyard or replays along a street)");
  }
  const SyntheticWorldOptions w;
  // OptionError names one other field: the highway's second key is written out.
  RejectChanged(
      {Used(o.world.moving_objects, w.moving_objects),
       Used(o.world.road_extension, w.road_extension),
       Used(o.world.object_clearance, w.object_clearance),
       Used(o.world.building_probability, w.building_probability),
       Used(o.world.parked_car_probability, w.parked_car_probability),
       Used(o.world.roadside_period, w.roadside_period), Used(o.world.grid.margin, w.grid.margin)},
      "applies to --scene street only (the highway has {other} and synth.traffic_per_km)",
      &o.highway.lanes);
}

// The kitti format: the courtyard flight and the rig's distortion keep their defaults.
void RejectEurocKeys(const SyntheticSequenceOptions& o) {
  const SyntheticEurocOptions d;
  const SyntheticEurocOptions& e = o.euroc;
  RejectChanged(
      {Used(e.courtyard.width, d.courtyard.width), Used(e.courtyard.depth, d.courtyard.depth),
       Used(e.flight.speed, d.flight.speed), Used(e.flight.height, d.flight.height)},
      "applies to the euroc format only");
  if (e.distortion != d.distortion) {
    throw InputError("--distortion applies to --format euroc only");
  }
}

// The euroc format: the kitti camera and drive keep their defaults, and so do the courtyard
// (with a replayed trajectory) or the street (without).
void RejectKittiKeys(const SyntheticSequenceOptions& o) {
  const StereoCamera c = SyntheticSequenceOptions::DefaultCamera();
  RejectChanged({Used(o.camera.width, c.width), Used(o.camera.height, c.height),
                 Used(o.camera.fx, c.fx), Used(o.camera.fy, c.fy), Used(o.camera.cx, c.cx),
                 Used(o.camera.cy, c.cy), Used(o.camera.baseline, c.baseline)},
                "does not apply to the euroc format (its rig is EuRoC's)");
  const SyntheticTrajectoryOptions t;
  const SyntheticTrajectoryOptions& ot = o.trajectory;
  RejectChanged({Used(ot.min_speed, t.min_speed), Used(ot.max_speed, t.max_speed),
                 Used(ot.turn_speed, t.turn_speed), Used(ot.min_turn_radius, t.min_turn_radius),
                 Used(ot.max_turn_radius, t.max_turn_radius), Used(ot.min_straight, t.min_straight),
                 Used(ot.max_straight, t.max_straight), Used(ot.slope, t.slope)},
                "the street drive does not apply to the euroc format (it flies "
                "{other} through a courtyard, or replays --trajectory)",
                &o.euroc.flight.speed);
  if (!o.trajectory_path.empty()) {
    const SyntheticEurocOptions d;
    const SyntheticEurocOptions& e = o.euroc;
    RejectChanged(
        {Used(e.courtyard.width, d.courtyard.width), Used(e.courtyard.depth, d.courtyard.depth),
         Used(e.flight.speed, d.flight.speed), Used(e.flight.height, d.flight.height)},
        "does not apply to a replayed trajectory (the street is laid out along it)");
    return;
  }
  const SyntheticWorldOptions w;
  RejectChanged(
      {Used(o.world.camera_height, w.camera_height), Used(o.world.moving_objects, w.moving_objects),
       Used(o.world.road_extension, w.road_extension),
       Used(o.world.object_clearance, w.object_clearance),
       Used(o.world.building_probability, w.building_probability),
       Used(o.world.parked_car_probability, w.parked_car_probability),
       Used(o.world.roadside_period, w.roadside_period),
       Used(o.world.grid.cell_size, w.grid.cell_size), Used(o.world.grid.margin, w.grid.margin)},
      "the street does not apply to the euroc format's courtyard (only with --trajectory)");
}

}  // namespace

StereoCamera SyntheticSequenceOptions::DefaultCamera() {
  StereoCamera c;
  c.fx = c.fy = 718.856;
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
    ThrowOptionError(&clearance, "the courtyard's clearance must be within [0.2, 10) m");
  }
}

void SyntheticSequenceOptions::Validate() const {
  ValidateOutput(*this);
  ValidateCamera(camera);
  right_error.Validate(camera);
  if (format != SyntheticFormat::kKitti) RejectKittiRendering(*this);
  if (right_error.HasField() && image.antialias_samples != 1) {
    ThrowOptionError(&image.antialias_samples,
                     "must be 1 with a right camera field (tabulated rays are not antialiased)");
  }
  world.Validate();
  image.Validate();
  trajectory.Validate();
  euroc.Validate();
  highway.Validate();
  ValidateScene(*this);
  if (format == SyntheticFormat::kKitti) {
    RejectEurocKeys(*this);
  } else {
    RejectKittiKeys(*this);
  }
}

}  // namespace stereovo
