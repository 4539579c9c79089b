// `stereovo run` on degraded but readable input (black, repeated, zero-disparity and noisy
// frames) must finish with one finite pose per frame; plus interruption by SIGINT / SIGTERM and
// run-to-run determinism.
#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "clip_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;
using test::ClipDir;
using test::LeftPath;
using test::RightPath;

// What the run command's summary line reports.
struct RunSummary {
  bool found = false;
  int frames = 0;
  int keyframes = 0;
  int lost = 0;
};

// Parses "N frames in T s (F fps), mode M, K keyframes, L lost -> OUT". (sscanf rather than
// std::regex, whose headers warn under GCC 12 with the sanitizers.)
RunSummary ParseSummary(const std::string& out) {
  RunSummary s;
  std::istringstream lines(out);
  for (std::string line; std::getline(lines, line);) {
    if (line.find(" frames in ") == std::string::npos) continue;
    char mode[16] = {0};
    s.found = std::sscanf(line.c_str(),
                          "%d frames in %*f s (%*f fps), mode %15[a-z], %d keyframes, %d lost",
                          &s.frames, mode, &s.keyframes, &s.lost) == 4;
    if (s.found) break;
  }
  return s;
}

class TrackingLossTest : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(ClipDir());
    seq_ = dir_ / "seq";
    output_ = dir_ / "traj.txt";
  }

  std::string RunCommand(const std::string& seq, const std::string& output,
                         const std::string& extra) const {
    return test::StereovoBinary() + " run --sequence " + seq + " --output " + output + " " + extra;
  }

  // Runs in pnp mode and checks the common outcome: exit 0, one complete finite pose per frame,
  // a summary line with that frame count. Returns the summary and fills *poses.
  RunSummary RunToCompletion(int frames, test::PoseFile* poses) const {
    std::string out;
    EXPECT_EQ(test::RunShell(RunCommand(seq_, output_, "--mode pnp"), &out), 0) << out;
    *poses = test::ParsePoseFile(output_);
    EXPECT_TRUE(poses->exists) << out;
    EXPECT_TRUE(poses->complete) << "a pose line is not 12 finite numbers\n"
                                 << test::ReadFile(output_);
    EXPECT_EQ(poses->rows.size(), static_cast<size_t>(frames));
    const RunSummary summary = ParseSummary(out);
    EXPECT_TRUE(summary.found) << out;
    EXPECT_EQ(summary.frames, frames) << out;
    EXPECT_TRUE(test::TempFilesIn(dir_.path()).empty());
    return summary;
  }

  test::TempDir dir_;
  std::string seq_;
  std::string output_;
};

// Distance between the camera positions of two pose rows.
double Distance(const std::vector<double>& a, const std::vector<double>& b) {
  const double dx = a[3] - b[3], dy = a[7] - b[7], dz = a[11] - b[11];
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

TEST_F(TrackingLossTest, FiveBlackFramesInTheMiddle) {
  test::MakeSequence(seq_, test::Range(0, 20));
  const cv::Mat black = cv::Mat::zeros(370, 1226, CV_8UC1);
  for (int i = 8; i < 13; ++i) {
    ASSERT_TRUE(cv::imwrite(LeftPath(seq_, i), black));
    ASSERT_TRUE(cv::imwrite(RightPath(seq_, i), black));
  }
  test::PoseFile poses;
  const RunSummary summary = RunToCompletion(20, &poses);
  EXPECT_GE(summary.lost, 5) << "black frames cannot be tracked";
  EXPECT_LT(summary.lost, 20);
}

TEST_F(TrackingLossTest, FrameRepeatedThreeTimes) {
  test::MakeSequence(seq_, {0, 1, 2, 3, 4, 5, 5, 5, 6, 7, 8, 9});
  test::PoseFile poses;
  const RunSummary summary = RunToCompletion(12, &poses);
  EXPECT_EQ(summary.lost, 0);
  ASSERT_EQ(poses.rows.size(), 12u);
  // The three copies of frame 5 are the same view: the camera must not move between them.
  EXPECT_LT(Distance(poses.rows[5], poses.rows[6]), 0.05);
  EXPECT_LT(Distance(poses.rows[5], poses.rows[7]), 0.05);
  EXPECT_GT(Distance(poses.rows[0], poses.rows[11]), 1.0) << "the camera does drive forward";
}

TEST_F(TrackingLossTest, RightImageReplacedByLeft) {
  test::MakeSequence(seq_, test::Range(0, 12));
  fs::copy_file(LeftPath(seq_, 6), RightPath(seq_, 6), fs::copy_options::overwrite_existing);
  test::PoseFile poses;
  const RunSummary summary = RunToCompletion(12, &poses);
  EXPECT_LE(summary.lost, 2);
}

TEST_F(TrackingLossTest, HeavyNoiseOnFiveFrames) {
  test::MakeSequence(seq_, test::Range(0, 15));
  cv::RNG rng(7);
  for (int i = 5; i < 10; ++i) {
    for (const std::string& path : {LeftPath(seq_, i), RightPath(seq_, i)}) {
      const cv::Mat img = cv::imread(path, cv::IMREAD_GRAYSCALE);
      ASSERT_FALSE(img.empty());
      cv::Mat noise(img.size(), CV_16SC1);
      rng.fill(noise, cv::RNG::NORMAL, 0.0, 40.0);
      cv::Mat noisy;
      img.convertTo(noisy, CV_16SC1);
      noisy += noise;
      noisy.convertTo(noisy, CV_8UC1);  // saturates to [0, 255]
      ASSERT_TRUE(cv::imwrite(path, noisy));
    }
  }
  test::PoseFile poses;
  const RunSummary summary = RunToCompletion(15, &poses);
  EXPECT_LE(summary.lost, 5);
}

// Interrupting a long run: the process is started directly (fork/exec), the signal is sent once
// it has finished a couple of frames, and the trajectory of the frames done must be on disk.
class InterruptTest : public TrackingLossTest, public ::testing::WithParamInterface<int> {};

// Bytes the process has read so far (/proc/PID/io "rchar"), or -1 when unavailable.
long long BytesRead(pid_t pid) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/io");
  std::string key;
  long long value = 0;
  while (in >> key >> value) {
    if (key == "rchar:") return value;
  }
  return -1;
}

TEST_P(InterruptTest, WritesTheTrajectorySoFar) {
  const int sig = GetParam();
  constexpr int kFrames = 102;  // the clip twice: long enough to be still running when signalled
  std::vector<int> source = test::Range(0, 51);
  const std::vector<int> again = test::Range(0, 51);
  source.insert(source.end(), again.begin(), again.end());
  test::MakeSequence(seq_, source, /*link=*/true);
  const std::string err = dir_ / "stderr.txt";

  const pid_t pid = ::fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const int fd = ::open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, STDOUT_FILENO);
    ::dup2(fd, STDERR_FILENO);
    const std::string bin = test::StereovoBinary();
    std::vector<std::string> args = {bin,        "run",   "--sequence", seq_,
                                     "--output", output_, "--mode",     "pnp"};
    std::vector<char*> argv;
    for (std::string& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    ::execv(bin.c_str(), argv.data());
    ::_exit(127);
  }
  // Frames 0 and 1 are done once the process has read pair 0 twice (Open and frame 0) and pair 1
  // and has started on pair 2. Without /proc/PID/io, fall back to waiting 3 s.
  const auto pair_bytes = [&](int i) {
    return static_cast<long long>(fs::file_size(LeftPath(seq_, i)) +
                                  fs::file_size(RightPath(seq_, i)));
  };
  const long long threshold = 2 * pair_bytes(0) + pair_bytes(1) + 1;
  bool exited_early = false;
  int status = 0;
  for (int waited_ms = 0; waited_ms < 120000; waited_ms += 20) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      exited_early = true;
      break;
    }
    const long long bytes = BytesRead(pid);
    if ((bytes >= 0 && bytes >= threshold) || (bytes < 0 && waited_ms >= 3000)) break;
    ::usleep(20000);
  }
  if (!exited_early) {
    ASSERT_EQ(::kill(pid, sig), 0);
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
  }
  const std::string log = test::ReadFile(err);
  ASSERT_FALSE(exited_early) << "the run ended before the signal was sent:\n" << log;
  ASSERT_TRUE(WIFEXITED(status)) << "killed by signal " << WTERMSIG(status) << "\n" << log;
  EXPECT_EQ(WEXITSTATUS(status), 128 + sig) << log;

  const size_t at = log.find("interrupted by signal ");
  ASSERT_NE(at, std::string::npos) << log;
  int noted_signal = 0;
  int noted_frames = -1;
  ASSERT_EQ(std::sscanf(log.c_str() + at, "interrupted by signal %d after %d frames", &noted_signal,
                        &noted_frames),
            2)
      << log;
  EXPECT_EQ(noted_signal, sig);
  const size_t done = static_cast<size_t>(noted_frames);
  const test::PoseFile poses = test::ParsePoseFile(output_);
  ASSERT_TRUE(poses.exists) << log;
  EXPECT_TRUE(poses.complete);
  EXPECT_EQ(poses.rows.size(), done);
  EXPECT_GE(poses.rows.size(), 1u);
  EXPECT_LT(poses.rows.size(), static_cast<size_t>(kFrames));
  EXPECT_TRUE(test::TempFilesIn(dir_.path()).empty());
}

INSTANTIATE_TEST_SUITE_P(Signals, InterruptTest, ::testing::Values(SIGINT, SIGTERM),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param == SIGINT ? "SIGINT" : "SIGTERM");
                         });

TEST_F(TrackingLossTest, DeterministicAcrossRunsAndThreadCounts) {
  test::MakeSequence(seq_, test::Range(0, 12));
  const std::string config = dir_ / "one_thread.yaml";
  test::WriteFile(config, "frontend:\n  threads: 1\n");
  std::string out;
  // Default configuration (ba mode, two frontend threads, seed 1), twice, then one thread.
  const std::vector<std::string> runs = {"", "", "--config " + config};
  std::vector<std::string> outputs;
  for (size_t k = 0; k < runs.size(); ++k) {
    const std::string output = dir_ / ("traj" + std::to_string(k) + ".txt");
    ASSERT_EQ(test::RunShell(RunCommand(seq_, output, runs[k]), &out), 0) << out;
    const test::PoseFile poses = test::ParsePoseFile(output);
    EXPECT_TRUE(poses.complete);
    EXPECT_EQ(poses.rows.size(), 12u);
    outputs.push_back(test::ReadFile(output));
  }
  EXPECT_EQ(outputs[0], outputs[1]) << "two runs of the same input differ";
  EXPECT_EQ(outputs[0], outputs[2]) << "frontend.threads: 1 differs from the default (2)";
}

// A window solve applied three frames after it started overlaps the tracking of two frames
// on the second thread; the result must still not depend on the thread count.
TEST_F(TrackingLossTest, DelayedWindowSolveIsDeterministicAcrossThreadCounts) {
  test::MakeSequence(seq_, test::Range(0, 12));
  std::vector<std::string> outputs;
  std::string out;
  for (const char* threads : {"1", "2"}) {
    const std::string config = dir_ / (std::string("lag_threads") + threads + ".yaml");
    test::WriteFile(config, std::string("frontend:\n  threads: ") + threads +
                                "\nwindow:\n  solve_every: 4\n  apply_after_frames: 3\n");
    const std::string output = dir_ / (std::string("lag") + threads + ".txt");
    ASSERT_EQ(test::RunShell(RunCommand(seq_, output, "--config " + config), &out), 0) << out;
    EXPECT_EQ(test::ParsePoseFile(output).rows.size(), 12u);
    outputs.push_back(test::ReadFile(output));
  }
  EXPECT_EQ(outputs[0], outputs[1]) << "frontend.threads: 1 and 2 differ with a delayed solve";
}

}  // namespace
}  // namespace stereovo
