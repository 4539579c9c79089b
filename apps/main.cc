// stereovo: one command line with subcommands.
#include <malloc.h>

#include <cstdio>
#include <cstring>
#include <exception>
#include <iostream>
#include <string>

#include <opencv2/core/utility.hpp>

#include "apps/commands.h"
#include "core/util/error.h"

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

}  // namespace

int main(int argc, char** argv) {
  // Every frame allocates and frees buffers of the same large sizes (images, pyramids, the
  // window solve's Jacobian, on short-lived threads too). By default glibc maps many of them
  // afresh and hands freed memory back, so each frame faults its pages in again; keeping
  // them in the heap cut a ba run's page faults from 28 k to 13 k and its CPU time by 7 %.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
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
      std::fprintf(stderr, "stereovo %s: error: %s\n", c.name, OneLine(e.what()).c_str());
      return stereovo::kExitBadInput;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "stereovo %s: internal error: %s\n", c.name,
                   OneLine(e.what()).c_str());
      return stereovo::kExitFailure;
    }
  }
  std::fprintf(stderr, "stereovo: unknown command '%s'\n", name.c_str());
  PrintUsage(stderr);
  return stereovo::kExitBadInput;
}
