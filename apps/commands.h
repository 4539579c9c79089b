#pragma once

#include <optional>
#include <string>
#include <vector>

namespace stereovo {

// The subcommands of stereovo and what each is given on the command line. apps/main.cc binds
// every field to its flag (names, help texts, types and choices are all there); a field keeps
// the value below when its flag is not given, an empty optional meaning "not given". Each
// command returns the process exit status; InputError escaping it is reported by main() as one
// line with status 2.

struct RunArgs {
  std::string sequence_dir;
  std::string layout = "auto";   // auto, kitti, euroc or rig (core/io/sequence_layout.h)
  std::string rig_path;          // Kalibr camchain.yaml of a rig; empty: DIR/camchain.yaml
  std::string frame = "camera";  // camera: the left camera's poses | body: the body frame's
  std::string output;
  std::string config_path;          // empty: the defaults
  std::optional<std::string> mode;  // pnp or ba; default from the config
  bool refine = false;
  bool loops = false;                     // close loops in the refinement (loops.enable)
  std::optional<std::string> loops_path;  // default: OUTPUT without .txt, then .loops.txt
  std::string format = "kitti";           // kitti or tum
  std::optional<std::string> gt_path;
  std::vector<double> lengths_m;  // empty: the default KITTI lengths
  std::optional<std::string> report_path;
  int first = 0;
  std::optional<int> last;  // default: the last frame
  std::optional<int> seed;  // default from the config
  bool quiet = false;
};
int RunCommand(const RunArgs& args);  // stereovo run

struct EvalArgs {
  std::string gt_path;  // a pose file, a EuRoC data.csv or a EuRoC sequence folder
  std::optional<std::string> gt_times_path;  // times.txt for a ground truth without times
  std::vector<std::string> est_paths;
  std::vector<std::string> labels;  // one per estimate, or none
  std::vector<double> lengths_m;    // empty: the default KITTI lengths
  std::optional<std::string> json_path;
  std::optional<std::string> plot_path;
  std::optional<std::string> loops_path;  // a run's loops file, marked on the first estimate
  bool allow_truncate = false;
  std::string associate = "auto";  // auto, time or index
  double t_max_diff_s = 0.01;
  double t_offset_s = 0.0;
  std::string align = "se3";  // se3, sim3 or none
};
int EvalCommand(const EvalArgs& args);  // stereovo eval

struct SynthArgs {
  std::string root;
  std::string format = "kitti";           // kitti or euroc
  std::optional<std::string> scene;       // street or highway (kitti only; default street)
  std::optional<std::string> distortion;  // radtan or none (euroc only; default radtan)
  std::optional<int> frames;              // default from the options, or the whole trajectory
  std::optional<int> seed;
  std::optional<std::string> trajectory_path;
  std::optional<std::string> name;
  std::optional<std::string> config_path;
  // The rendered right camera's errors (RightCameraError), over the configuration's.
  std::optional<double> right_cx_offset;
  std::optional<double> right_cy_offset;
  std::vector<double> right_rotation_deg;  // empty or x, y, z
  std::vector<double> right_field_px;      // empty or rows, columns
  std::optional<double> baseline_error_m;
  std::optional<double> right_time_offset_ms;
  std::optional<double> repeat_roadside_m;  // synth.repeat_roadside_m, over the configuration's
  bool flatten_height = false;              // synth.flatten_height (true: over the configuration's)
};
int SynthCommand(const SynthArgs& args);  // stereovo synth

struct DemoArgs {
  std::string out_dir = "demo_output";
  int frames = 300;
  std::optional<int> seed;
  std::string config_path;
};
int DemoCommand(const DemoArgs& args);  // stereovo demo

struct CompareArgs {
  std::string sequence_dir;
  std::string layout = "auto";   // as for run
  std::string rig_path;          // as for run
  std::string frame = "camera";  // as for run
  std::string gt_path;           // as run --gt takes it
  std::string out_dir = "compare_output";
  std::string config_path;
  std::vector<double> lengths_m;  // empty: the default KITTI lengths
  int first = 0;
  std::optional<int> last;  // default: the last frame
  bool loops = false;       // ba_refine closes loops (as the config's loops.enable)
};
int CompareCommand(const CompareArgs& args);  // stereovo compare

struct BenchmarkArgs {
  std::string dataset_root;  // required unless merge_dirs is given
  std::string sequences = "00-10";
  std::string mode = "ba";  // pnp or ba
  int jobs = 1;
  std::string out_dir = "benchmark_output";
  std::optional<std::string> config_path;
  std::vector<double> lengths_m;        // empty: the default KITTI lengths
  std::optional<std::string> shard;     // "K/N": run only part K of N (apps/shard_plan.h)
  std::vector<std::string> merge_dirs;  // combine these shard folders instead of running
};
int BenchmarkCommand(const BenchmarkArgs& args);  // stereovo benchmark

struct CalibCheckArgs {
  std::string sequence_dir;
  std::string layout = "auto";  // as for run
  std::string rig_path;
  std::string config_path;  // empty: the defaults; the mode is ba and the offset estimated
  std::optional<std::string> json_path;
  std::optional<std::string> output;  // the trajectory, when given
  std::string format = "kitti";       // of the trajectory: kitti or tum
  // A configuration for run: --config's options with the measured corrections (WrittenConfig).
  std::optional<std::string> write_config;
  int first = 0;
  std::optional<int> last;  // default: the last frame
  bool quiet = false;
};
int CalibCheckCommand(const CalibCheckArgs& args);  // stereovo calib-check

// Exit statuses.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

}  // namespace stereovo
