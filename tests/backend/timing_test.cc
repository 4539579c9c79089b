// Timings for the report, not assertions (the machine may be shared): run with
//   build/bin/test_backend --gtest_also_run_disabled_tests --gtest_filter='*DISABLED_Timing*'
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <vector>

#include <gtest/gtest.h>

#include "backend/batch_refiner.h"
#include "backend/sliding_window_optimizer.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

// Median wall time in ms; also prints the median process CPU time, which on a shared machine is
// the better estimate of the unloaded cost (everything here is single-threaded).
template <typename F>
double MedianMs(int runs, F&& f) {
  std::vector<double> ms, cpu_ms;
  for (int i = 0; i < runs; ++i) {
    const auto start = std::chrono::steady_clock::now();
    const std::clock_t cpu_start = std::clock();
    f();
    cpu_ms.push_back(1e3 * static_cast<double>(std::clock() - cpu_start) / CLOCKS_PER_SEC);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu_ms.begin(), cpu_ms.end());
  std::printf("  (median cpu %.3f ms, wall %.3f ms, %d runs)\n", cpu_ms[cpu_ms.size() / 2],
              ms[ms.size() / 2], runs);
  return ms[ms.size() / 2];
}

TEST(DISABLED_Timing, WindowAndBatch) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  for (const SchurSolver solver :
       {SchurSolver::kAuto, SchurSolver::kSparseSchur, SchurSolver::kDenseSchur}) {
    for (bool align : {false, true}) {
      // What BundleSettings held by default before the options were shared, no time budget.
      BundleOptions o(/*max_iterations=*/10, /*refine_iterations_after_culling=*/5,
                      /*max_landmark_depth=*/200.0);
      o.use_alignment_residual = align;
      o.alignment_weight = 1.0;
      BundleSolveSettings s;
      s.linear_solver = solver;
      int iterations = 0;
      const double ms = MedianMs(21, [&] {
        WindowProblem p = scene.initial;
        iterations = SolveBundle(scene.camera, o, s, &p).iterations;
      });
      std::printf("window 8 kf / 400 lm / %zu obs, %s, alignment %d: median %.2f ms (%d it)\n",
                  scene.initial.observations.size(), ToName(solver), align, ms, iterations);
    }
  }
  {
    WindowOptimizerOptions options;  // defaults, with the 0.05 s budget they had
    options.max_solver_time_s = 0.05;
    const double ms = MedianMs(21, [&] {
      WindowProblem p = scene.initial;
      Optimize(scene.camera, options, &p);
    });
    std::printf("Optimize() with default options and a 0.05 s budget: median %.2f ms\n", ms);
  }

  test::SceneSpec spec;
  spec.keyframes = 30;
  spec.landmarks = 1500;
  const test::Scene big = test::MakeScene(spec);
  for (const SchurSolver solver : {SchurSolver::kSparseSchur, SchurSolver::kDenseSchur}) {
    const BundleOptions o(/*max_iterations=*/100, /*refine_iterations_after_culling=*/20,
                          /*max_landmark_depth=*/200.0);
    BundleSolveSettings s;
    s.fix_first_keyframe = true;
    s.linear_solver = solver;
    const double batch_ms = MedianMs(3, [&] {
      WindowProblem p = big.initial;
      SolveBundle(big.camera, o, s, &p);
    });
    std::printf("batch 30 kf / 1500 lm / %zu obs, %s: median %.1f ms\n",
                big.initial.observations.size(), ToName(solver), batch_ms);
  }
}

}  // namespace
}  // namespace stereovo
