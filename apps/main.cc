// stereovo: one command line with subcommands.
#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include <opencv2/core/utility.hpp>

#include "apps/commands.h"
#include "core/error.h"

namespace {

struct Subcommand {
  const char* name;
  int (*run)(int, char**);
  const char* summary;
};

const Subcommand kSubcommands[] = {
    {"run", stereovo::RunCommand, "run the odometry on a KITTI-layout sequence"},
    {"eval", stereovo::EvalCommand, "evaluate trajectories against ground truth (KITTI metric, ATE, RPE)"},
    {"synth", stereovo::SynthCommand, "render a synthetic stereo sequence with exact ground truth"},
    {"demo", stereovo::DemoCommand, "render, run and evaluate a synthetic sequence end to end"},
    {"compare", stereovo::CompareCommand, "run pnp, ba and ba+refine on one sequence and compare"},
    {"benchmark", stereovo::BenchmarkCommand, "run a KITTI odometry dataset and print a leaderboard table"},
};

void PrintUsage(std::FILE* out) {
  std::fprintf(out, "usage: stereovo <command> [options]\n\ncommands:\n");
  for (const Subcommand& c : kSubcommands) std::fprintf(out, "  %-10s %s\n", c.name, c.summary);
  std::fprintf(out, "\n'stereovo <command> --help' describes a command's options.\n");
}

}  // namespace

int main(int argc, char** argv) {
  // OpenCV would otherwise print its own error banners; the library reports errors itself.
  cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });
  if (argc < 2) {
    PrintUsage(stderr);
    return stereovo::kExitBadInput;
  }
  const std::string name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    PrintUsage(stdout);
    return stereovo::kExitOk;
  }
  for (const Subcommand& c : kSubcommands) {
    if (name != c.name) continue;
    try {
      return c.run(argc - 2, argv + 2);
    } catch (const stereovo::InputError& e) {
      std::fprintf(stderr, "stereovo %s: error: %s\n", c.name, e.what());
      return stereovo::kExitBadInput;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stereovo %s: internal error: %s\n", c.name, e.what());
      return stereovo::kExitFailure;
    }
  }
  std::fprintf(stderr, "stereovo: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return stereovo::kExitBadInput;
}
