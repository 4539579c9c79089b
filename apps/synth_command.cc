// stereovo synth: renders a synthetic stereo sequence with exact ground truth.
#include <cstdio>
#include <string>

#include "apps/args.h"
#include "apps/commands.h"
#include "core/synth/sequence_writer.h"
#include "core/synth/synthetic_config.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

const char* kUsage =
    "usage: stereovo synth --output ROOT [--frames N] [--seed S] [--trajectory POSES.txt]\n"
    "                      [--name 00] [--config FILE]\n"
    "\n"
    "Renders a synthetic street in the KITTI odometry layout: ROOT/sequences/NAME/image_0,\n"
    "image_1, calib.txt, times.txt and the ground truth ROOT/poses/NAME.txt.\n"
    "  --frames N       frames to render (default 300, or the whole --trajectory)\n"
    "  --seed S         seed of the world, the drive and the noise (default 1)\n"
    "  --trajectory F   replay a KITTI pose file; the street is laid out along it\n"
    "  --name NAME      sequence name (default 00)\n"
    "  --config FILE    YAML with synth.* keys (image size, noise, exposure, blur, ...)\n";

}  // namespace

int SynthCommand(int argc, char** argv) {
  const Args args(argc, argv, {"output", "frames", "seed", "trajectory", "name", "config"},
                  {"help"});
  if (args.Switch("help")) {
    std::fputs(kUsage, stdout);
    return kExitOk;
  }
  const std::string root = args.Require("output");
  SyntheticSequenceOptions options =
      args.Has("config") ? LoadSyntheticOptions(args.Get("config")) : SyntheticSequenceOptions();
  if (args.Has("frames")) {
    options.frames = args.GetInt("frames", 0);
    if (options.frames < 1) throw InputError("--frames must be at least 1");
  }
  if (args.Has("seed")) {
    const int seed = args.GetInt("seed", 1);
    if (seed < 0) throw InputError("--seed must be >= 0");
    options.world.seed = static_cast<uint64_t>(seed);
  }
  if (args.Has("trajectory")) options.trajectory_path = args.Get("trajectory");
  if (args.Has("name")) options.name = args.Get("name");
  options.Validate();

  const SyntheticSequenceInfo info = WriteSyntheticSequence(root, options, [](int done, int total) {
    if (done % 50 == 0 || done == total) std::fprintf(stderr, "\rrendered %d/%d", done, total);
    if (done == total) std::fputc('\n', stderr);
  });
  std::printf("wrote %d frames to %s (ground truth %s) in %.1f s, %.2f frames/s\n", info.frames,
              info.sequence_dir.c_str(), info.poses_path.c_str(), info.render_seconds,
              info.render_seconds > 0 ? info.frames / info.render_seconds : 0.0);
  return kExitOk;
}

}  // namespace stereovo
