#include <unistd.h>

#include <csignal>
#include <cstdio>
#include <string>

#include "apps/args.h"
#include "apps/commands.h"
#include "backend/odometry.h"
#include "core/atomic_file.h"
#include "core/error.h"
#include "core/kitti_sequence.h"
#include "core/stage_timer.h"
#include "core/trajectory_io.h"

namespace stereovo {

namespace {

volatile std::sig_atomic_t g_signal = 0;
void OnSignal(int sig) { g_signal = sig; }

const char* kUsage =
    "usage: stereovo run --sequence DIR --output FILE [--config FILE] [--mode pnp|ba]\n"
    "                    [--format kitti|tum] [--gt FILE] [--report FILE.json]\n"
    "                    [--first N] [--last M] [--seed S] [--quiet]\n";

}  // namespace

int RunCommand(int argc, char** argv) {
  if (argc >= 1 && std::string(argv[0]) == "--help") {
    std::printf("%s", kUsage);
    return kExitOk;
  }
  const Args args(argc, argv,
                  {"sequence", "output", "config", "mode", "format", "gt", "report", "first",
                   "last", "seed"},
                  {"quiet"});
  const std::string sequence_dir = args.Require("sequence");
  const std::string output = args.Require("output");
  const TrajectoryFormat format = ParseTrajectoryFormat(args.Get("format", "kitti"));
  OdometryOptions options = LoadOdometryOptions(args.Get("config"));
  if (args.Has("mode")) {
    options.mode = args.Get("mode");
    if (options.mode != "pnp" && options.mode != "ba") {
      throw InputError("--mode must be 'pnp' or 'ba', got '" + options.mode + "'");
    }
  }
  if (args.Has("seed")) {
    const int seed = args.GetInt("seed", 1);
    if (seed < 0) throw InputError("--seed must be >= 0");
    options.seed = static_cast<uint64_t>(seed);
  }
  const bool quiet = args.Switch("quiet");

  const KittiSequence seq = KittiSequence::Open(sequence_dir);
  if (!seq.has_times_file() && !quiet) {
    std::fprintf(stderr, "warning: %s/times.txt is missing; assuming 0.1 s between frames\n",
                 sequence_dir.c_str());
  }
  const int first = args.GetInt("first", 0);
  const int last = args.GetInt("last", static_cast<int>(seq.size()) - 1);
  if (first < 0 || first >= static_cast<int>(seq.size())) {
    throw InputError("--first must be in [0, " + std::to_string(seq.size() - 1) + "]");
  }
  if (last < first || last >= static_cast<int>(seq.size())) {
    throw InputError("--last must be in [" + std::to_string(first) + ", " +
                     std::to_string(seq.size() - 1) + "]");
  }
  CheckWritable(output);
  if (args.Has("report")) CheckWritable(args.Get("report"));

  Odometry odometry(seq.camera(), options);
  StageTimes times;
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const bool tty = ::isatty(STDERR_FILENO);
  const int total = last - first + 1;
  Stopwatch wall;
  std::vector<double> stamps;
  auto write_output = [&]() {
    Trajectory traj;
    traj.poses = odometry.Poses();
    traj.timestamps = stamps;
    WriteTrajectory(output, traj, format);
  };
  int done = 0;
  for (int i = first; i <= last; ++i) {
    if (g_signal != 0) break;
    Stopwatch decode;
    StereoFrame frame;
    try {
      frame = seq.Read(static_cast<size_t>(i));
    } catch (const InputError&) {
      write_output();  // the trajectory so far is kept
      throw;
    }
    times.Add("decode", decode.ElapsedMs());
    Stopwatch step;
    const FrameStatus st = odometry.ProcessFrame(frame, &times);
    if (getenv("SVO_DEBUG")) std::fprintf(stderr, "frame %d tracked %d kf %d inliers %d %s\n", i, st.tracked, st.keyframe, st.inliers, st.note.c_str());
    times.Add("frame", step.ElapsedMs());
    stamps.push_back(frame.timestamp);
    ++done;
    if (!quiet) {
      const double fps = done / std::max(1e-9, wall.ElapsedMs() / 1000.0);
      if (tty) {
        std::fprintf(stderr, "\r[%5d/%5d] %6.1f fps  keyframes %d  lost %d", done, total, fps,
                     odometry.num_keyframes(), odometry.lost_frames());
      } else if (done % 100 == 0) {
        std::fprintf(stderr, "[%d/%d] %.1f fps, keyframes %d, lost %d\n", done, total, fps,
                     odometry.num_keyframes(), odometry.lost_frames());
      }
    }
  }
  if (!quiet && tty) std::fprintf(stderr, "\n");
  write_output();
  const double seconds = wall.ElapsedMs() / 1000.0;
  if (g_signal != 0) {
    std::fprintf(stderr, "interrupted by signal %d after %d frames: %s holds their poses\n",
                 static_cast<int>(g_signal), done, output.c_str());
    return 128 + static_cast<int>(g_signal);
  }
  if (!quiet) {
    std::fprintf(stderr, "%d frames in %.2f s (%.1f fps), mode %s, %d keyframes, %d lost -> %s\n",
                 done, seconds, done / std::max(1e-9, seconds), options.mode.c_str(),
                 odometry.num_keyframes(), odometry.lost_frames(), output.c_str());
    std::string stages;
    for (const char* stage : {"decode", "detect", "stereo", "associate", "pose", "backend"}) {
      if (!times.samples().count(stage)) continue;
      char buf[96];
      std::snprintf(buf, sizeof(buf), "  %s %.1f/%.1f", stage, times.Percentile(stage, 50),
                    times.Percentile(stage, 95));
      stages += buf;
    }
    std::fprintf(stderr, "stage ms (median/p95):%s\n", stages.c_str());
  }
  return kExitOk;
}

}  // namespace stereovo
