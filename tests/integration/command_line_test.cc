// The stereovo command line itself: help texts, and flags that are unknown, missing, of the wrong
// type or out of their choices. None of these cases reads a file.
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test_support.h"

namespace stereovo {
namespace {

struct Output {
  int status = 0;
  std::string out;  // stdout
  std::string err;  // stderr
};

Output Stereovo(const std::string& args) {
  Output o;
  const std::string command = test::StereovoBinary() + " " + args;
  o.status = test::RunShell("(" + command + " 2>/dev/null)", &o.out);
  test::RunShell("(" + command + " 2>&1 >/dev/null)", &o.err);
  return o;
}

// Status 2, nothing on stdout and one line on stderr that starts with the command's prefix and
// names `flag`.
void ExpectFlagError(const std::string& command, const std::string& args, const std::string& flag) {
  const Output o = Stereovo(command + " " + args);
  EXPECT_EQ(o.status, 2) << args << "\n" << o.err;
  EXPECT_EQ(o.out, "") << args;
  ASSERT_FALSE(o.err.empty()) << args;
  EXPECT_EQ(o.err.find('\n'), o.err.size() - 1) << "expected one line:\n" << o.err;
  EXPECT_EQ(o.err.rfind("stereovo " + command + ": error: ", 0), 0u) << o.err;
  EXPECT_NE(o.err.find(flag), std::string::npos) << "'" << flag << "' not in " << o.err;
}

TEST(CommandLine, HelpListsEveryCommand) {
  for (const char* help : {"--help", "-h", "help"}) {
    const Output o = Stereovo(help);
    EXPECT_EQ(o.status, 0) << help;
    EXPECT_EQ(o.err, "") << help;
    for (const char* command :
         {"run", "eval", "synth", "demo", "compare", "benchmark", "calib-check"}) {
      EXPECT_NE(o.out.find("  " + std::string(command) + " "), std::string::npos) << command << "\n"
                                                                                  << o.out;
    }
  }
}

TEST(CommandLine, NoOrUnknownCommandPrintsUsageToStderr) {
  Output o = Stereovo("");
  EXPECT_EQ(o.status, 2);
  EXPECT_EQ(o.out, "");
  EXPECT_NE(o.err.find("benchmark"), std::string::npos) << o.err;
  for (const char* unknown : {"runn", "--version", "-x"}) {
    o = Stereovo(unknown);
    EXPECT_EQ(o.status, 2) << unknown;
    EXPECT_EQ(o.out, "") << unknown;
    EXPECT_EQ(o.err.rfind("stereovo: unknown command '" + std::string(unknown) + "'\n", 0), 0u)
        << o.err;
    EXPECT_NE(o.err.find("benchmark"), std::string::npos) << o.err;
  }
}

TEST(CommandLine, EachCommandsHelpNamesEveryFlag) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> commands = {
      {"run",
       {"--sequence", "--output", "--config", "--mode", "--refine", "--format", "--gt", "--lengths",
        "--report", "--first", "--last", "--seed", "--quiet"}},
      {"eval",
       {"--gt", "--gt-times", "--est", "--label", "--lengths", "--json", "--plot",
        "--allow-truncate", "--associate", "--t-max-diff", "--t-offset", "--align"}},
      {"synth",
       {"--output", "--format", "--scene", "--distortion", "--frames", "--seed", "--trajectory",
        "--name", "--config"}},
      {"demo", {"--output", "--frames", "--seed", "--config"}},
      {"compare",
       {"--sequence", "--layout", "--rig", "--frame", "--gt", "--out", "--config", "--lengths",
        "--first", "--last"}},
      {"benchmark",
       {"--dataset", "--sequences", "--mode", "--jobs", "--out", "--config", "--lengths", "--shard",
        "--merge"}},
      {"calib-check",
       {"--sequence", "--layout", "--rig", "--config", "--json", "--output", "--format",
        "--write-config", "--first", "--last", "--quiet"}},
  };
  for (const auto& [command, flags] : commands) {
    for (const char* help : {" --help", " -h"}) {
      const Output o = Stereovo(command + help);
      EXPECT_EQ(o.status, 0) << command;
      EXPECT_EQ(o.err, "") << command;
      EXPECT_NE(o.out.find("stereovo " + command), std::string::npos) << o.out;
      for (const std::string& flag : flags) {
        EXPECT_NE(o.out.find("  " + flag + " "), std::string::npos)
            << command << " " << flag << "\n"
            << o.out;
      }
    }
  }
  // --help wins over the other flags, even bad ones.
  EXPECT_EQ(Stereovo("run --frobnicate --help").status, 0);
}

TEST(CommandLine, UnknownFlagsAndExtraArguments) {
  ExpectFlagError("run", "--sequence s --output o --frobnicate", "--frobnicate");
  ExpectFlagError("eval", "--gt g --est e --jsn j.json", "--jsn");
  ExpectFlagError("synth", "--output x -v", "-v");
  ExpectFlagError("run", "--sequence s --output o stray", "stray");
  // A repeatable flag takes one value per occurrence.
  ExpectFlagError("eval", "--gt g --est a.txt b.txt", "b.txt");
}

TEST(CommandLine, MissingValuesAndRequiredFlags) {
  ExpectFlagError("run", "--sequence s --output", "--output");
  ExpectFlagError("run", "--output o", "--sequence");
  ExpectFlagError("run", "--sequence s", "--output");
  ExpectFlagError("eval", "--est e", "--gt");
  ExpectFlagError("eval", "--gt g", "--est");
  ExpectFlagError("synth", "--frames 10", "--output");
  ExpectFlagError("compare", "--sequence s", "--gt");
  ExpectFlagError("benchmark", "--jobs 2", "--dataset");
  ExpectFlagError("calib-check", "--json j.json", "--sequence");
  ExpectFlagError("calib-check", "--sequence s --json", "--json");
}

TEST(CommandLine, ValuesOfTheWrongType) {
  ExpectFlagError("synth", "--output x --frames abc", "--frames");
  ExpectFlagError("synth", "--output x --frames 2.5", "--frames");
  ExpectFlagError("run", "--sequence s --output o --first 1e300", "--first");
  ExpectFlagError("run", "--sequence s --output o --last 7x", "--last");
  ExpectFlagError("demo", "--seed nan", "--seed");
  ExpectFlagError("benchmark", "--dataset d --jobs ''", "--jobs");
  ExpectFlagError("eval", "--gt g --est e --lengths 10,abc", "--lengths");
  ExpectFlagError("eval", "--gt g --est e --lengths inf", "--lengths");
  ExpectFlagError("run", "--sequence s --output o --lengths ''", "--lengths");
}

TEST(CommandLine, ValuesOutOfRangeOrChoices) {
  ExpectFlagError("run", "--sequence s --output o --mode foo", "--mode");
  ExpectFlagError("benchmark", "--dataset d --mode BA", "--mode");
  ExpectFlagError("run", "--sequence s --output o --format png", "--format");
  ExpectFlagError("eval", "--gt g --est e --align umeyama", "--align");
  ExpectFlagError("eval", "--gt g --est e --associate nearest", "--associate");
  ExpectFlagError("eval", "--gt g --est e --t-max-diff 10ms", "--t-max-diff");
  ExpectFlagError("eval", "--gt g --est e --t-offset nan", "--t-offset");
  ExpectFlagError("run", "--sequence s --output o --seed -1", "--seed");
  ExpectFlagError("synth", "--output x --seed -3", "--seed");
  ExpectFlagError("demo", "--frames 9", "--frames");
  ExpectFlagError("run", "--sequence s --output o --mode pnp --refine", "--refine");
  ExpectFlagError("run", "--sequence s --output o --mode ba --mode pnp", "--mode");
  for (const char* shard : {"0/2", "3/2", "1/0", "abc", "1/", "-1/2"}) {
    ExpectFlagError("benchmark",
                    "--dataset /nonexistent --sequences 00 --shard " + std::string(shard),
                    "--shard: '" + std::string(shard) + "'");
  }
  // --merge takes everything from the shards' manifests.
  ExpectFlagError("benchmark", "--merge a,b --shard 1/2", "--shard");
  ExpectFlagError("benchmark", "--merge a,b --dataset d", "--dataset");
  ExpectFlagError("benchmark", "--merge a,b --mode pnp", "--mode");
  ExpectFlagError("benchmark", "--sequences 00", "--dataset is required");
  ExpectFlagError("benchmark", "--dataset /nonexistent --sequences 00,01,00", "sequence 00 twice");
}

TEST(CommandLine, IntegersAreDecimal) {
  // 065 is 65 (out of range), not octal 53; 6e1 is 60, within range: the command gets as far as
  // the missing dataset.
  ExpectFlagError("benchmark", "--dataset /nonexistent --jobs 065", "--jobs must be in [1, 64]");
  ExpectFlagError("benchmark", "--dataset /nonexistent --sequences 00 --jobs 6e1",
                  "/nonexistent/sequences/00");
}

}  // namespace
}  // namespace stereovo
