// Two refinements of the same drive run at the same time, in two threads of one process, give
// the same poses bit for bit, and the same as one run with every solve on the calling thread.
// What this guards: a solve's floating-point sums must not depend on the thread it ran on, on
// the heap arena or stack its blocks were allocated from (Ceres orders the blocks of an
// elimination group by address), or on how the machine's load interleaves the threads
// (docs/measurements.md, "Concurrent refinements").
#include <pthread.h>

#include <array>
#include <functional>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "backend/odometry.h"
#include "backend/sliding_window_optimizer.h"
#include "support/street_drive.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr int kFrames = 24;

// The street drive, rendered once for the file.
const test::StreetDrive& StreetDrive() {
  static const test::StreetDrive drive = test::RenderStreetDrive(kFrames, 5);
  return drive;
}

// ba with --refine in blocks of 6 keyframes, so that most blocks are solved while the run goes
// on; the disparity offset is estimated (the default), so its parameter block takes part in
// every solve. `threads` 2: window solves, blocks and the right image's extraction on threads of
// their own; 1: all of it on the calling thread. dense_schur_max_keyframes 0 gives every block
// to SPARSE_SCHUR (CHOLMOD), 300 to DENSE_SCHUR.
OdometryOptions RefineOptions(int threads, int dense_schur_max_keyframes) {
  OdometryOptions options;
  options.mode = OdometryMode::kBa;
  options.refine = true;
  options.frontend.threads = threads;
  options.batch.block_keyframes = 6;
  options.batch.block_overlap = 2;
  options.batch.dense_schur_max_keyframes = dense_schur_max_keyframes;
  return options;
}

struct RunResult {
  std::vector<Pose> poses;  // T_w_c of every frame
  BackendStats stats;
};

RunResult RunOdometry(const test::StreetDrive& drive, const OdometryOptions& options) {
  Odometry odometry(drive.camera, options);
  for (const StereoFrame& frame : drive.frames) {
    odometry.ProcessFeatures(odometry.frontend().Extract(frame));
  }
  odometry.Finish();
  return {odometry.Poses(), odometry.backend_stats()};
}

// Bit-for-bit equality of every pose; names the first frame that differs.
void ExpectIdentical(const RunResult& a, const RunResult& b, const std::string& what) {
  ASSERT_EQ(a.poses.size(), b.poses.size()) << what;
  for (size_t i = 0; i < a.poses.size(); ++i) {
    ASSERT_TRUE(a.poses[i].matrix() == b.poses[i].matrix())
        << what << ": frame " << i << " differs, by up to "
        << (a.poses[i].matrix() - b.poses[i].matrix()).cwiseAbs().maxCoeff() << " in an element";
  }
  EXPECT_EQ(a.stats.refine.iterations, b.stats.refine.iterations) << what;
  EXPECT_EQ(a.stats.disparity_offset.px, b.stats.disparity_offset.px) << what;
}

class ConcurrentRefinementTest : public ::testing::TestWithParam<int> {};

TEST_P(ConcurrentRefinementTest, TwoRunsSideBySideAreBitIdentical) {
  const test::StreetDrive& drive = StreetDrive();
  const int dense_max = GetParam();
  const RunResult serial = RunOdometry(drive, RefineOptions(1, dense_max));
  // The refinement ran in several blocks and estimated the offset: the path under test.
  ASSERT_GE(serial.stats.refine.blocks, 3);
  EXPECT_EQ(serial.stats.refine.failed_blocks, 0);
  EXPECT_TRUE(serial.stats.disparity_offset.estimated);

  // Two concurrent runs: each starts its solve threads while the other's are alive or just
  // gone, so the heap arenas and stacks their blocks are allocated from differ.
  const OdometryOptions threaded = RefineOptions(2, dense_max);
  RunResult a, b;
  std::thread first([&] { a = RunOdometry(drive, threaded); });
  std::thread second([&] { b = RunOdometry(drive, threaded); });
  first.join();
  second.join();
  ExpectIdentical(a, b, "the two concurrent runs");
  ExpectIdentical(serial, a, "the serial run and a concurrent one");
}

// Runs `work` on a thread whose stack is in static storage, below every heap allocation (the
// heap lies above the program's data), whereas the main thread's stack lies above them all.
void RunOnStaticStack(const std::function<void()>& work) {
  alignas(64) static std::array<unsigned char, 8 << 20> stack;
  pthread_attr_t attr;
  ASSERT_EQ(pthread_attr_init(&attr), 0);
  ASSERT_EQ(pthread_attr_setstack(&attr, stack.data(), stack.size()), 0);
  pthread_t thread;
  const auto call = [](void* f) -> void* {
    (*static_cast<const std::function<void()>*>(f))();
    return nullptr;
  };
  ASSERT_EQ(pthread_create(&thread, &attr, call, const_cast<std::function<void()>*>(&work)), 0);
  pthread_join(thread, nullptr);
  pthread_attr_destroy(&attr);
}

// The cause the concurrent runs above catch only now and then, made certain: a window with an
// estimated disparity offset solved on the main thread and on a thread whose stack lies below
// the heap. A parameter block on the solve's stack would come first in its elimination group on
// the one and last on the other (Ceres orders a group by address), and so would the sums.
TEST(SolveBundle, ResultDoesNotDependOnWhereTheCallersStackLies) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem shifted = scene.initial;
  for (StereoObservation& o : shifted.observations) {
    if (o.IsStereo()) o.uvu.z() += 1.3;
  }
  shifted.disparity_offset.estimate = true;
  WindowProblem on_main = shifted;
  ASSERT_TRUE(Optimize(scene.camera, WindowOptimizerOptions(), &on_main).usable);
  WindowProblem below_heap = shifted;
  bool usable = false;
  RunOnStaticStack(
      [&] { usable = Optimize(scene.camera, WindowOptimizerOptions(), &below_heap).usable; });
  ASSERT_TRUE(usable);
  EXPECT_EQ(on_main.disparity_offset.value, below_heap.disparity_offset.value);
  for (size_t i = 0; i < on_main.keyframes.size(); ++i) {
    EXPECT_TRUE(on_main.keyframes[i].T_c_w.matrix() == below_heap.keyframes[i].T_c_w.matrix())
        << "keyframe " << i;
  }
  for (size_t i = 0; i < on_main.landmarks.size(); ++i) {
    ASSERT_EQ(on_main.landmarks[i].p_w, below_heap.landmarks[i].p_w) << "landmark " << i;
  }
}

INSTANTIATE_TEST_SUITE_P(Schur, ConcurrentRefinementTest, ::testing::Values(300, 0),
                         [](const ::testing::TestParamInfo<int>& info) {
                           return std::string(info.param > 0 ? "Dense" : "Sparse");
                         });

}  // namespace
}  // namespace stereovo
