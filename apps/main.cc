// stereovo: one command line with subcommands. This file binds every flag of every subcommand
// (CLI11 does the parsing); apps/*_command.cc do the work.
#include <malloc.h>

#include <cmath>
#include <cstdio>
#include <exception>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core/utility.hpp>

#include "apps/calib_check_verdict.h"
#include "apps/commands.h"
#include "backend/odometry_options.h"
#include "core/config/text_parsing.h"
#include "core/eval/trajectory_metrics.h"
#include "core/io/sequence_layout.h"
#include "core/util/error.h"

namespace stereovo {
namespace {

// Integer flags accept what they always have: a finite number with an integral value within
// +-2e9 ("1000", "1e3"), decimal also with leading zeros ("010" is 10, where CLI11's own
// conversion would read octal 8). The text is rewritten in plain decimal for CLI11 to convert.
CLI::Validator IntegerText() {
  return CLI::Validator(
      [](std::string& text) {
        double v = 0.0;
        // Range first: converting a double outside long long's range is undefined behaviour.
        if (!ParseFiniteDouble(text, &v) || v < -2e9 || v > 2e9 || v != std::trunc(v)) {
          return "expects an integer, got '" + text + "'";
        }
        text = std::to_string(static_cast<long long>(v));
        return std::string();
      },
      "", "integer");
}

template <typename T>
CLI::Option* AddInteger(CLI::App* command, const std::string& flag, T* value,
                        const std::string& help, const std::string& type_name) {
  return command->add_option(flag, *value, help)->transform(IntegerText())->type_name(type_name);
}

// A flag whose value is one of `choices`; shown as "--flag a|b".
template <typename T>
CLI::Option* AddChoice(CLI::App* command, const std::string& flag, T* value,
                       const std::vector<std::string>& choices, const std::string& help) {
  std::string type_name;
  for (const std::string& c : choices) type_name += (type_name.empty() ? "" : "|") + c;
  return command->add_option(flag, *value, help)
      ->check(CLI::IsMember(choices).description(""))
      ->type_name(type_name);
}

// Accepts a finite number; otherwise the error says "expects <expected>, got '<text>'".
CLI::Validator FiniteNumberText(const std::string& expected) {
  return CLI::Validator(
      [expected](std::string& text) {
        double v = 0.0;
        return ParseFiniteDouble(text, &v) ? std::string()
                                           : "expects " + expected + ", got '" + text + "'";
      },
      "", "number");
}

// --lengths L1,L2,..: KITTI segment lengths, each a finite number.
CLI::Option* AddLengths(CLI::App* command, std::vector<double>* lengths, const std::string& help) {
  return command->add_option("--lengths", *lengths, help)
      ->delimiter(',')
      ->allow_extra_args(false)
      ->check(FiniteNumberText("comma-separated numbers"))
      ->type_name("L1,L2,..");
}

// A flag with a finite number as its value, shown as "--flag TYPE_NAME".
template <typename T>
CLI::Option* AddNumber(CLI::App* command, const std::string& flag, T* value,
                       const std::string& help, const std::string& type_name) {
  return command->add_option(flag, *value, help)
      ->check(FiniteNumberText("a number"))
      ->type_name(type_name);
}

// A flag with a value in seconds: a finite number.
CLI::Option* AddSeconds(CLI::App* command, const std::string& flag, double* value,
                        const std::string& help) {
  return command->add_option(flag, *value, help)
      ->check(FiniteNumberText("a number of seconds"))
      ->type_name("SECONDS");
}

// A flag with a text value (a path, a name), shown in the help as "--flag TYPE_NAME".
template <typename T>
CLI::Option* AddText(CLI::App* command, const std::string& flag, T* value, const std::string& help,
                     const std::string& type_name = "FILE") {
  return command->add_option(flag, *value, help)->type_name(type_name);
}

// --sequence (required), --layout and --rig: a sequence folder of any layout and how to read it.
void AddSequenceFlags(CLI::App* command, std::string* dir, std::string* layout,
                      std::string* rig_path) {
  AddText(command, "--sequence", dir,
          "sequence folder: KITTI (image_0/, image_1/, calib.txt), EuRoC (mav0/) or a rig "
          "(left/, right/)",
          "DIR")
      ->required();
  AddChoice(command, "--layout", layout, AllNames<SequenceLayout>(),
            "folder layout (default auto: detected from the folder)");
  AddText(command, "--rig", rig_path,
          "Kalibr camchain of a rig (cam0, cam1, T_cn_cnm1; default DIR/camchain.yaml)",
          "camchain.yaml");
}

// --first and --last: the frames [first, last] of a sequence.
void AddFrameRangeFlags(CLI::App* command, int* first, std::optional<int>* last) {
  AddInteger(command, "--first", first, "first frame of the range (default 0)", "N");
  AddInteger(command, "--last", last, "last frame of the range, inclusive (default the last)", "M");
}

// A subcommand: its flags, bound to an argument struct, and the function that runs it.
struct Subcommand {
  CLI::App* app;
  std::function<int()> run;
};

Subcommand AddRun(CLI::App* stereovo, RunArgs* a) {
  CLI::App* c = stereovo->add_subcommand("run", "run the odometry on a stereo sequence");
  c->footer(
      "Reads the KITTI odometry layout (image_0/, image_1/, calib.txt, times.txt; rectified),\n"
      "a KITTI raw drive (image_00/data, image_01/data, timestamps.txt, the day's\n"
      "calib_cam_to_cam.txt in the parent folder; _sync drives as they are, unrectified ones\n"
      "rectified on load into KITTI's P_rect geometry), the EuRoC/ASL layout (mav0/cam0,\n"
      "mav0/cam1: data.csv, data/, sensor.yaml) or a rig's left/ and right/ folders with a\n"
      "Kalibr camchain (--rig); raw cameras are undistorted and rectified on load\n"
      "(cv::stereoRectify). The poses written are of the left camera in its own raw\n"
      "(unrectified) frame (KITTI raw: of the rectified camera 00, as KITTI's ground truth),\n"
      "relative to the first frame; --frame body writes the body frame's (EuRoC's T_BS, a\n"
      "camchain's T_cam_imu) to compare with EuRoC's ground truth. TUM output carries the\n"
      "dataset's timestamps (EuRoC's nanoseconds as seconds with 9 decimals; KITTI raw's\n"
      "date-times as seconds since 1970-01-01 of their own clock).");
  AddSequenceFlags(c, &a->sequence_dir, &a->layout, &a->rig_path);
  AddChoice(c, "--frame", &a->frame, {"camera", "body"},
            "poses of the left camera (default) or of the body frame");
  AddText(c, "--output", &a->output, "trajectory, one pose per input frame, the first the identity")
      ->required();
  AddText(c, "--config", &a->config_path,
          "YAML configuration (configs/kitti.yaml documents every key)");
  AddChoice(c, "--mode", &a->mode, AllNames<OdometryMode>(),
            "frontend only, or with the sliding-window bundle adjustment");
  c->add_flag(
      "--refine", a->refine,
      "batch bundle adjustment over all keyframes, in blocks as they leave the window (ba)");
  c->add_flag("--loops", a->loops,
              "close loops in the refinement (needs --refine; sets loops.enable): verified "
              "revisits, an SE(3) pose graph");
  AddText(c, "--loops-file", &a->loops_path,
          "where --loops writes the accepted loops (default: OUTPUT with .loops.txt for .txt)",
          "FILE");
  AddChoice(c, "--format", &a->format, {"kitti", "tum"}, "output format (default kitti)");
  AddText(c, "--gt", &a->gt_path,
          "ground truth as eval takes it, for the summary (a KITTI pose file by frame index; TUM, "
          "EuRoC or KITTI raw oxts/ by time)");
  AddLengths(c, &a->lengths_m, "KITTI segment lengths for --gt (default 100,...,800 m)");
  AddText(c, "--report", &a->report_path,
          "frames, fps, stage times, keyframes, lost frames, evaluation", "FILE.json");
  AddFrameRangeFlags(c, &a->first, &a->last);
  AddInteger(c, "--seed", &a->seed, "RANSAC seed (default from the config, 1)", "S");
  c->add_flag("--quiet", a->quiet, "no progress or summary on stderr");
  return {c, [a] { return RunCommand(*a); }};
}

Subcommand AddEval(CLI::App* stereovo, EvalArgs* a) {
  CLI::App* c = stereovo->add_subcommand(
      "eval", "evaluate trajectories against ground truth (KITTI metric, ATE, RPE)");
  c->footer(
      "Pose files: KITTI (12 numbers a line, no times), TUM ('time tx ty tz qx qy qz qw') or the\n"
      "EuRoC/ASL ground truth CSV (timestamp_ns, p x y z, q w x y z[, v, bw, ba]; --gt may name\n"
      "the sequence folder holding mav0/state_groundtruth_estimate0/data.csv), or a KITTI raw\n"
      "drive's oxts/ folder (or the drive): its packets become poses of the rectified camera 00\n"
      "(the raw devkit's convertOxtsToPose, then T_cam_imu = R_rect_00 T_cam_velo T_velo_imu from\n"
      "the day's calibration files), with the packets' times.\n"
      "\n"
      "Pairing (--associate auto): when both files have times (TUM, EuRoC, or KITTI with\n"
      "--gt-times), each estimate pose is paired with the nearest ground-truth time within\n"
      "--t-max-diff, one to one, closest pairs first (as the TUM benchmark's associate.py; evo\n"
      "pairs alike unless two poses compete for one); otherwise pose i with pose i, the frame\n"
      "counts equal (or --allow-truncate).\n"
      "All metrics are computed over the paired poses in time order: the KITTI segments (one\n"
      "start every 10 paired poses), ATE, RPE over 1 frame, over 1 m of ground-truth path and\n"
      "over 1 s (n/a without times), and the endpoint drift.\n"
      "\n"
      "--align places the estimate for the ATE only: se3 (default) fits rotation and translation\n"
      "(Umeyama), sim3 also a scale (reported), none fits nothing and makes the first poses\n"
      "coincide (both trajectories relative to their first pose, the convention of the KITTI\n"
      "metric, RPE and drift, which --align does not change).");
  AddText(c, "--gt", &a->gt_path,
          "ground truth: pose file, EuRoC data.csv or folder, KITTI raw oxts/", "PATH")
      ->required();
  AddText(c, "--gt-times", &a->gt_times_path,
          "times of a KITTI-format ground truth, one a line (KITTI times.txt)");
  c->add_option("--est", a->est_paths, "estimated poses (repeat for several estimates)")
      ->allow_extra_args(false)
      ->type_name("FILE")
      ->required();
  c->add_option("--label", a->labels,
                "legend name of each --est, in order (default: the file stem)")
      ->allow_extra_args(false)
      ->type_name("NAME");
  AddLengths(c, &a->lengths_m, "KITTI segment lengths in metres (default 100,200,...,800)");
  AddText(c, "--json", &a->json_path, "write the metrics as JSON");
  AddText(c, "--plot", &a->plot_path, "write a top-view and error-vs-length plot", "FILE.png");
  AddText(c, "--loops", &a->loops_path,
          "a run's loops file: each loop's relative pose against the ground truth's; with --plot "
          "drawn on the first --est",
          "FILE");
  c->add_flag("--allow-truncate", a->allow_truncate,
              "paired by index: evaluate the common prefix when the frame counts differ");
  AddChoice(c, "--associate", &a->associate, {"auto", "time", "index"},
            "pair poses by time or by line (default auto: by time when both have times)");
  AddSeconds(c, "--t-max-diff", &a->t_max_diff_s,
             "largest time difference of a pair, seconds (default 0.01)");
  AddSeconds(c, "--t-offset", &a->t_offset_s,
             "seconds added to the estimates' times before pairing (default 0)");
  AddChoice(c, "--align", &a->align, AllNames<TrajectoryAlignment>(),
            "ATE alignment: se3, sim3 (with scale) or none (default se3)");
  return {c, [a] { return EvalCommand(*a); }};
}

Subcommand AddSynth(CLI::App* stereovo, SynthArgs* a) {
  CLI::App* c = stereovo->add_subcommand(
      "synth", "render a synthetic stereo sequence with exact ground truth");
  c->footer(
      "--format kitti (default): a street drive seen by a rectified KITTI-like pair (1241x376,\n"
      "f 718.9 px, baseline 0.54 m, 10 Hz) in the KITTI odometry layout: ROOT/sequences/NAME/\n"
      "image_0, image_1, calib.txt, times.txt and the ground truth ROOT/poses/NAME.txt.\n"
      "\n"
      "--format euroc: a raw, unrectified EuRoC-like rig (752x480, f ~458 px, radial-tangential\n"
      "distortion, baseline 0.11 m, cam1 turned 0.8 deg, 20 Hz; EuRoC V1's calibration) flying\n"
      "at ~0.8 m/s through a walled courtyard, in the EuRoC/ASL layout: ROOT/NAME/mav0/body.yaml,\n"
      "cam0/ and cam1/ (sensor.yaml, data.csv, data/<ns>.png) and the body's ground truth\n"
      "state_groundtruth_estimate0/data.csv (z-up world). --distortion none renders the same\n"
      "world, path and noise through pinhole cameras and writes zero coefficients.\n"
      "\n"
      "Calibration errors (kitti): the right camera is rendered off the calibration that\n"
      "calib.txt states. --right-cx-offset PX moves its principal point by PX, so measured\n"
      "disparities come out PX too small; --right-cy-offset and --right-rotation-deg offset the\n"
      "rows (and a rotation about y shifts disparities by about f*tan(angle)). --baseline-error-m\n"
      "scales every stereo depth and so the whole trajectory: a pure scale that no image can\n"
      "reveal, only ground truth (or another sensor) can. --right-time-offset-ms T (kitti and\n"
      "euroc) takes each right image T ms after the left (before, for T < 0), from where the\n"
      "rig is then along the path (interpolated between the frames), as two independently\n"
      "exposed cameras do: turning at w rad/s it shifts the right image by about f*w*T px.\n"
      "\n"

      "--scene highway (kitti only): a highway through open country instead of the street, two\n"
      "carriageways of synth.lanes lanes (3), guard rails, signs, traffic both ways, tree lines\n"
      "and hills 30-300 m out, so that most features are far away (like KITTI 01); replay\n"
      "e.g. --trajectory kitti-gt/01.txt along it. Sharp curves become single-lane ramps.");
  AddText(c, "--output", &a->root, "root folder of the sequence", "ROOT")->required();
  AddChoice(c, "--format", &a->format, {"kitti", "euroc"}, "output layout and rig (default kitti)");
  AddText(c, "--scene", &a->scene, "world of a kitti sequence: street or highway (default street)",
          "street|highway");
  AddChoice(c, "--distortion", &a->distortion, {"radtan", "none"},
            "lens distortion of the euroc rig (default radtan; euroc only)");
  AddInteger(c, "--frames", &a->frames, "frames to render (default 300, or the whole --trajectory)",
             "N");
  AddInteger(c, "--seed", &a->seed, "seed of the world, the path and the noise (default 1)", "S");
  AddText(c, "--trajectory", &a->trajectory_path,
          "replay a KITTI pose file as the (left) camera path; the street is laid out along it",
          "POSES.txt");
  AddText(c, "--name", &a->name, "sequence name (default 00; euroc: synthetic_euroc)", "NAME");
  AddNumber(c, "--right-cx-offset", &a->right_cx_offset,
            "render the right camera with principal point cx + PX (calib.txt keeps cx)", "PX");
  AddNumber(c, "--right-cy-offset", &a->right_cy_offset,
            "render the right camera with principal point cy + PX (calib.txt keeps cy)", "PX");
  AddNumber(c, "--right-rotation-deg", &a->right_rotation_deg,
            "turn the rendered right camera about its x, y and z axes (degrees)", "X,Y,Z")
      ->delimiter(',')
      ->expected(3)
      ->allow_extra_args(false);
  AddNumber(c, "--baseline-error-m", &a->baseline_error_m,
            "render with baseline = stated + M (a pure scale of the trajectory)", "M");
  AddNumber(c, "--right-time-offset-ms", &a->right_time_offset_ms,
            "take the right (euroc: cam1) images T ms after the left, |T| <= 50 (times.txt, "
            "ground truth and calib.txt stay the left's)",
            "T");
  AddNumber(c, "--right-field-px", &a->right_field_px,
            "bend the right image's columns by a static saddle: pixel (u, v) sees column u + "
            "ROWS y^2 - COLUMNS x^2, x and y from the principal point over the half image, "
            "|ROWS|, |COLUMNS| <= 50 (real KITTI rectifications: about 0.8,0.7)",
            "ROWS,COLUMNS")
      ->delimiter(',')
      ->expected(2)
      ->allow_extra_args(false);
  AddNumber(c, "--repeat-roadside-m", &a->repeat_roadside_m,
            "street: lay the same roadside (buildings, trees, cars, textures) every P m of road, "
            "P >= 20, so that places P m apart look alike (default 0: off)",
            "P");
  c->add_flag("--flatten-height", a->flatten_height,
              "with --trajectory: replay the drive flat (height, pitch and roll 0), so that a "
              "place revisited at another height is one place (e.g. kitti-gt/09)");
  AddText(c, "--config", &a->config_path,
          "YAML with synth.* keys (image size, noise, exposure, blur, flight speed, ...)");
  return {c, [a] { return SynthCommand(*a); }};
}

Subcommand AddDemo(CLI::App* stereovo, DemoArgs* a) {
  CLI::App* c =
      stereovo->add_subcommand("demo", "render, run and evaluate a synthetic sequence end to end");
  c->footer(
      "Renders a synthetic stereo sequence with exact ground truth (a drive with turns), runs the\n"
      "odometry in pnp and ba modes, evaluates both and prints a table. Writes DIR/synthetic/\n"
      "(the rendered KITTI-layout sequence), DIR/{pnp,ba}.txt, DIR/report.json, DIR/top_view.png.");
  AddText(c, "--output", &a->out_dir, "output folder (default demo_output)", "DIR");
  AddInteger(c, "--frames", &a->frames, "frames to render (default 300, at least 10)", "N");
  AddInteger(c, "--seed", &a->seed, "seed of the synthetic world (default 1)", "S");
  AddText(c, "--config", &a->config_path, "YAML configuration of the odometry");
  return {c, [a] { return DemoCommand(*a); }};
}

Subcommand AddCompare(CLI::App* stereovo, CompareArgs* a) {
  CLI::App* c =
      stereovo->add_subcommand("compare", "run pnp, ba and ba+refine on one sequence and compare");
  c->footer(
      "Runs pnp, ba and ba+refine with the same config, prints ATE, drift, t_err, r_err and fps\n"
      "for each, and writes DIR/{pnp,ba,ba_refine}.txt, DIR/compare.json and DIR/compare.png.\n"
      "Reads every layout run reads; --gt is paired with the frames as by run --gt.");
  AddSequenceFlags(c, &a->sequence_dir, &a->layout, &a->rig_path);
  AddChoice(c, "--frame", &a->frame, {"camera", "body"},
            "poses of the left camera (default) or of the body frame");
  AddText(c, "--gt", &a->gt_path,
          "ground truth as eval takes it (a KITTI pose file by frame index; TUM, EuRoC or KITTI "
          "raw oxts/ by time)")
      ->required();
  AddText(c, "--out", &a->out_dir, "output folder (default compare_output)", "DIR");
  AddText(c, "--config", &a->config_path, "YAML configuration of the odometry");
  c->add_flag("--loops", a->loops,
              "ba_refine closes loops (loops.enable); they are written to DIR/ba_refine.loops.txt "
              "and marked in compare.png");
  AddLengths(c, &a->lengths_m, "KITTI segment lengths (default 100,...,800 m)");
  AddFrameRangeFlags(c, &a->first, &a->last);
  return {c, [a] { return CompareCommand(*a); }};
}

Subcommand AddBenchmark(CLI::App* stereovo, BenchmarkArgs* a) {
  CLI::App* c = stereovo->add_subcommand(
      "benchmark", "run a KITTI odometry dataset and print a leaderboard table");
  c->footer(
      "ROOT holds sequences/NN/ and poses/NN.txt (the KITTI odometry layout). Each sequence runs\n"
      "in its own process (N at a time); DIR/NN.txt is written in the KITTI submission format and\n"
      "a table per sequence and over all (segments pooled as the devkit does) is printed.\n"
      "DIR/NN.result.json holds each sequence's evaluation and segments, DIR/shard.json what ran.\n"
      "\n"
      "--shard K/N runs part K of N, the same split on every machine (by frame count: longest\n"
      "first to the part with the fewest frames); --merge DIR1,DIR2,.. --out DIR checks that the\n"
      "parts hold every sequence once, copies their files and prints the table and writes the\n"
      "benchmark.json of the whole run.");
  CLI::Option* dataset =
      AddText(c, "--dataset", &a->dataset_root, "dataset root (required unless --merge)", "ROOT");
  CLI::Option* sequences =
      AddText(c, "--sequences", &a->sequences,
              "sequences to run: 00-10, 00,03,07 or a mix (default 00-10)", "LIST");
  CLI::Option* mode =
      AddChoice(c, "--mode", &a->mode, AllNames<OdometryMode>(), "odometry mode (default ba)");
  CLI::Option* jobs =
      AddInteger(c, "--jobs", &a->jobs, "sequences run at a time, 1 to 64 (default 1)", "N");
  AddText(c, "--out", &a->out_dir, "output folder (default benchmark_output)", "DIR");
  CLI::Option* config =
      AddText(c, "--config", &a->config_path, "YAML configuration of the odometry");
  CLI::Option* lengths =
      AddLengths(c, &a->lengths_m, "KITTI segment lengths (default 100,...,800 m)");
  CLI::Option* shard =
      AddText(c, "--shard", &a->shard, "run part K of N of the sequences (1 <= K <= N)", "K/N");
  CLI::Option* merge =
      c->add_option("--merge", a->merge_dirs,
                    "combine the --out folders of the shards of one benchmark into --out")
          ->delimiter(',')
          ->allow_extra_args(false)
          ->type_name("DIR1,DIR2,..");
  // Flags of a run, not of a merge.
  const std::vector<CLI::Option*> not_with_merge = {dataset, sequences, mode, jobs,
                                                    config,  lengths,   shard};
  return {c, [a, merge, not_with_merge] {
            for (const CLI::Option* o : not_with_merge) {
              if (merge->count() > 0 && o->count() > 0) {
                throw InputError("--merge and " + o->get_name() +
                                 " exclude each other (a merge runs nothing; the shards' "
                                 "shard.json files describe the benchmark)");
              }
            }
            return BenchmarkCommand(*a);
          }};
}

Subcommand AddCalibCheck(CLI::App* stereovo, CalibCheckArgs* a) {
  CLI::App* c = stereovo->add_subcommand(
      "calib-check", "check a stereo rig's calibration against what the odometry measures");
  c->footer(
      "Runs the odometry (mode ba, whatever the config says) over the sequence with the\n"
      "disparity offset estimated, and measures the row offset of the stereo matches on every\n"
      "frame. Prints a short report and a one-line verdict: \"consistent\", or which number of\n"
      "the calibration looks off and by how much (calib.txt P1 for KITTI, cam1's intrinsics and\n"
      "extrinsics for EuRoC and Kalibr rigs, where the amounts are in rectified pixels).\n"
      "\n"
      "Disparity offset: measured disparity minus the one motion parallax implies; negative means\n"
      "the measured disparities are too small, i.e. the right camera's principal point cx is\n"
      "stated too small by |offset|. It needs motion: a resting camera gives \"not observable\".\n"
      "Row offset: v_right - v_left of the stereo matches (the rectification residual), its "
      "median\n"
      "and MAD, and its change across the image (a roll of the right camera) and down it (its\n"
      "vertical focal length); a constant offset is the right camera's cy or a pitch.\n"
      "Exposure time offset (with backend.estimate_time_offset: true in --config): how many ms\n"
      "after the left image the right one was taken; in motion it moves the right image by the\n"
      "image motion over that time, which a constant disparity offset cannot absorb.\n"
      "Profile: the offset read by 8 bands of rows and 8 of columns, each its own offset with\n"
      "the window's poses shared (backend.disparity_offset_profile_rows, _columns in --config);\n"
      "bands that differ beyond their sigmas disagree about the geometry, which one offset\n"
      "cannot reconcile. It does not change the estimate.\n"
      "Disparity field: a static saddle estimated beside the offset, u_right + offset +\n"
      "rows y^2 - columns x^2 (x, y from the principal point over the half image; px), which\n"
      "the profile then reads what is left of (backend.disparity_field_rows_px, _columns_px\n"
      "set it for run; ba estimates it too, backend.estimate_disparity_field). calib-check\n"
      "estimates it under a prior of at least 1 px per window (run's default is 0.2), so that\n"
      "a short clip's windows reach it.\n"
      "\n" +
      DescribeCalibCheckThresholds() +
      "\n\n"
      "--json FILE: disparity_offset_px, disparity_offset_sigma_px (null when not estimated),\n"
      "disparity_offset_observable, disparity_offset_row_profile and _column_profile (each band's\n"
      "begin_px, end_px, px, sigma_px, windows), row_offset_median_px, row_offset_mad_px, the\n"
      "trend slopes, time_offset_ms, time_offset_sigma_ms (null when not estimated),\n"
      "disparity_field_rows_px, _columns_px and their _sigma_px, the checks'\n"
      "outcomes, frames_used (frames processed), verdict, findings, the calibration and the\n"
      "thresholds.\n"
      "--write-config FILE: a configuration for `stereovo run --config FILE` on this rig with its\n"
      "calibration files as they are: every key, with --config's values (or the defaults) and\n"
      "the corrections found: backend.disparity_offset_px the offset when it is off, and\n"
      "backend.disparity_field_rows_px, _columns_px the field when it is off (each 0 when\n"
      "consistent, as --config had it when undetermined). Whoever corrects calib.txt instead\n"
      "sets disparity_offset_px to 0 there.\n"
      "The exit status is 0 whatever the verdict, 2 on bad input.");
  AddSequenceFlags(c, &a->sequence_dir, &a->layout, &a->rig_path);
  AddText(c, "--config", &a->config_path,
          "YAML configuration (configs/kitti.yaml documents every key)");
  AddText(c, "--json", &a->json_path, "write the measurements and the verdict as JSON");
  AddText(c, "--output", &a->output, "also write the trajectory, as run does");
  AddChoice(c, "--format", &a->format, {"kitti", "tum"}, "trajectory format (default kitti)");
  AddText(c, "--write-config", &a->write_config,
          "write --config's options with the corrections found as a configuration for run");
  AddFrameRangeFlags(c, &a->first, &a->last);
  c->add_flag("--quiet", a->quiet, "no progress on stderr");
  return {c, [a] { return CalibCheckCommand(*a); }};
}

// Errors are reported as one line: trailing newlines are dropped and control characters that
// come from the input (a quoted YAML "a\nb", a file name) are shown escaped.
std::string OneLine(const char* text) {
  std::string in(text);
  while (!in.empty() && (in.back() == '\n' || in.back() == '\r')) in.pop_back();
  std::string out;
  for (const char ch : in) {
    const unsigned char c = static_cast<unsigned char>(ch);
    if (c == '\n') {
      out += "\\n";
    } else if (c == '\r') {
      out += "\\r";
    } else if (c < 0x20 || c == 0x7f) {
      char buf[8];
      std::snprintf(buf, sizeof(buf), "\\x%02x", c);
      out += buf;
    } else {
      out += ch;
    }
  }
  return out;
}

int Main(int argc, char** argv) {
  CLI::App app("", "stereovo");
  app.require_subcommand(1);
  RunArgs run;
  EvalArgs eval;
  SynthArgs synth;
  DemoArgs demo;
  CompareArgs compare;
  BenchmarkArgs benchmark;
  CalibCheckArgs calib_check;
  const Subcommand commands[] = {AddRun(&app, &run),
                                 AddEval(&app, &eval),
                                 AddSynth(&app, &synth),
                                 AddDemo(&app, &demo),
                                 AddCompare(&app, &compare),
                                 AddBenchmark(&app, &benchmark),
                                 AddCalibCheck(&app, &calib_check)};
  // After the subcommands, which would otherwise inherit it.
  app.footer("'stereovo <command> --help' describes a command's options.");

  if (argc < 2) {
    std::fputs(app.help().c_str(), stderr);
    return kExitBadInput;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    std::fputs(app.help().c_str(), stdout);
    return kExitOk;
  }
  const Subcommand* command = nullptr;
  for (const Subcommand& c : commands) {
    if (c.app->get_name() == name) command = &c;
  }
  if (command == nullptr) {
    std::fprintf(stderr, "stereovo: unknown command '%s'\n", name.c_str());
    std::fputs(app.help().c_str(), stderr);
    return kExitBadInput;
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::fputs(app.help().c_str(), stdout);  // the subcommand's help
    return kExitOk;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "stereovo %s: error: %s (see --help)\n", name.c_str(),
                 OneLine(e.what()).c_str());
    return kExitBadInput;
  }
  try {
    return command->run();
  } catch (const InputError& e) {
    std::fprintf(stderr, "stereovo %s: error: %s\n", name.c_str(), OneLine(e.what()).c_str());
    return kExitBadInput;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "stereovo %s: internal error: %s\n", name.c_str(),
                 OneLine(e.what()).c_str());
    return kExitFailure;
  }
}

}  // namespace
}  // namespace stereovo

int main(int argc, char** argv) {
  // Every frame allocates and frees buffers of the same large sizes (images, pyramids, the
  // window solve's Jacobian). glibc's defaults would map them afresh and hand them back, faulting
  // their pages in every frame; keeping them in the heap trades a little memory for CPU time
  // (docs/measurements.md, "Allocator thresholds").
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // OpenCV would otherwise print its own error banners; the library reports errors itself.
  cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });
  return stereovo::Main(argc, argv);
}
