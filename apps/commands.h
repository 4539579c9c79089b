#pragma once

namespace stereovo {

// Each subcommand receives the arguments after its name. It returns the process exit status;
// InputError escaping it is reported by main() as one line with status 2.
int RunCommand(int argc, char** argv);        // stereovo run
int EvalCommand(int argc, char** argv);       // stereovo eval
int SynthCommand(int argc, char** argv);      // stereovo synth
int DemoCommand(int argc, char** argv);       // stereovo demo
int CompareCommand(int argc, char** argv);    // stereovo compare
int BenchmarkCommand(int argc, char** argv);  // stereovo benchmark

// Exit statuses.
constexpr int kExitOk = 0;
constexpr int kExitFailure = 1;
constexpr int kExitBadInput = 2;

}  // namespace stereovo
