// stereovo synth: renders a synthetic stereo sequence with exact ground truth.
#include <cmath>
#include <cstdio>
#include <string>

#include "apps/commands.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"
#include "synth/sequence_writer.h"
#include "synth/synthetic_config.h"

namespace stereovo {

int SynthCommand(const SynthArgs& args) {
  SyntheticSequenceOptions defaults;
  if (!FromName(args.format, &defaults.format)) {
    throw InputError("--format must be kitti or euroc, got '" + args.format + "'");
  }
  if (args.distortion) {
    if (defaults.format != SyntheticFormat::kEuroc) {
      throw InputError("--distortion applies to --format euroc only");
    }
    if (!FromName(*args.distortion, &defaults.euroc.distortion)) {
      throw InputError("--distortion must be radtan or none, got '" + *args.distortion + "'");
    }
  }
  if (args.scene && !FromName(*args.scene, &defaults.scene)) {
    ThrowConfigError(SyntheticKey(defaults, &defaults.scene),
                     "--scene must be street or highway, got '" + *args.scene + "'");
  }
  if (args.trajectory_path) defaults.trajectory_path = *args.trajectory_path;
  SyntheticSequenceOptions options =
      args.config_path ? LoadSyntheticOptions(*args.config_path, defaults) : defaults;
  if (args.frames) {
    options.frames = *args.frames;
    if (options.frames < 1) throw InputError("--frames must be at least 1");
  }
  if (args.seed) {
    if (*args.seed < 0) throw InputError("--seed must be >= 0");
    options.world.seed = static_cast<uint64_t>(*args.seed);
  }
  if (args.trajectory_path) options.trajectory_path = *args.trajectory_path;
  if (args.name) options.name = *args.name;
  RightCameraError& r = options.right_error;
  if (args.right_cx_offset) r.cx_offset_px = *args.right_cx_offset;
  if (args.right_cy_offset) r.cy_offset_px = *args.right_cy_offset;
  if (args.right_rotation_deg.size() == 3) {
    r.rotation_x_deg = args.right_rotation_deg[0];
    r.rotation_y_deg = args.right_rotation_deg[1];
    r.rotation_z_deg = args.right_rotation_deg[2];
  }
  if (args.baseline_error_m) r.baseline_error_m = *args.baseline_error_m;
  if (args.right_time_offset_ms) r.time_offset_ms = *args.right_time_offset_ms;
  if (args.right_field_px.size() == 2) {
    r.field_rows_px = args.right_field_px[0];
    r.field_columns_px = args.right_field_px[1];
  }
  if (args.repeat_roadside_m) options.world.roadside_period = *args.repeat_roadside_m;
  if (args.flatten_height) options.flatten_height = true;
  if (args.scene) options.scene = defaults.scene;  // over the configuration's synth.scene
  // A bad value from a flag is reported by its key, as one from the file.
  ValidateSyntheticOptions(options);

  const SyntheticSequenceInfo info =
      WriteSyntheticSequence(args.root, options, [](int done, int total) {
        if (done % 50 == 0 || done == total) std::fprintf(stderr, "\rrendered %d/%d", done, total);
        if (done == total) std::fputc('\n', stderr);
      });
  RightCameraError calibration = r;
  calibration.time_offset_ms = 0.0;
  calibration.field_rows_px = calibration.field_columns_px = 0.0;
  if (!calibration.IsExact()) {
    std::printf(
        "right camera rendered off calib.txt: cx %+g px, cy %+g px, rotation (%g, %g, %g) deg, "
        "baseline %+g m\n",
        r.cx_offset_px, r.cy_offset_px, r.rotation_x_deg, r.rotation_y_deg, r.rotation_z_deg,
        r.baseline_error_m);
  }
  if (r.HasField()) {
    std::printf(
        "right image's columns bent by %+g px y^2 %+g px -x^2 (x, y over the half image; the "
        "disparity field calib-check reads)\n",
        r.field_rows_px, r.field_columns_px);
  }
  if (r.time_offset_ms != 0.0) {
    std::printf(
        "right images taken %g ms %s the left ones (the timestamps, ground truth and "
        "calibration are the left camera's)\n",
        std::abs(r.time_offset_ms), r.time_offset_ms > 0.0 ? "after" : "before");
  }
  if (options.world.roadside_period > 0.0) {
    std::printf("roadside repeated every %g m of road\n", options.world.roadside_period);
  }
  std::printf("wrote %d frames to %s (ground truth %s) in %.1f s, %.2f frames/s\n", info.frames,
              info.sequence_dir.c_str(), info.poses_path.c_str(), info.render_seconds,
              info.render_seconds > 0 ? info.frames / info.render_seconds : 0.0);
  return kExitOk;
}

}  // namespace stereovo
