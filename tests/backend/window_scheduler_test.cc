#include "backend/window_scheduler.h"

#include <atomic>
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

// A solver that records where it ran and marks the problem it solved.
struct RecordingSolver {
  std::atomic<int> calls{0};
  std::thread::id thread;

  WindowScheduler::Solver Get() {
    return [this](WindowProblem* problem) {
      thread = std::this_thread::get_id();
      problem->landmarks.push_back({7, Eigen::Vector3d(1, 2, 3), false});
      ++calls;
      WindowSolveSummary summary;
      summary.usable = true;
      return summary;
    };
  }
};

TEST(WindowScheduler, InlineSolvesInStartAndLandsAtTheDueFrame) {
  RecordingSolver solver;
  WindowScheduler scheduler(solver.Get(), false);
  EXPECT_FALSE(scheduler.pending());
  scheduler.Start(std::make_unique<WindowSolve>(), 12);
  EXPECT_EQ(solver.calls, 1);
  EXPECT_EQ(solver.thread, std::this_thread::get_id());
  EXPECT_TRUE(scheduler.pending());
  EXPECT_FALSE(scheduler.DueBefore(11));
  EXPECT_TRUE(scheduler.DueBefore(12));
  EXPECT_TRUE(scheduler.DueBefore(13));
  double wait_ms = -1.0;
  const std::unique_ptr<WindowSolve> landed = scheduler.Land(&wait_ms);
  ASSERT_NE(landed, nullptr);
  EXPECT_TRUE(landed->summary.usable);
  ASSERT_EQ(landed->problem.landmarks.size(), 1u);
  EXPECT_GE(wait_ms, 0.0);
  EXPECT_FALSE(scheduler.pending());
  EXPECT_FALSE(scheduler.DueBefore(100));
}

TEST(WindowScheduler, BackgroundSolvesOnAnotherThreadAndLandWaitsForIt) {
  RecordingSolver solver;
  WindowScheduler scheduler(solver.Get(), true);
  scheduler.Start(std::make_unique<WindowSolve>(), 3);
  EXPECT_FALSE(scheduler.DueBefore(2));
  double wait_ms = 0.0;
  const std::unique_ptr<WindowSolve> landed = scheduler.Land(&wait_ms);  // may land early
  ASSERT_NE(landed, nullptr);
  EXPECT_EQ(solver.calls, 1);
  EXPECT_NE(solver.thread, std::this_thread::get_id());
  EXPECT_EQ(landed->problem.landmarks.size(), 1u);
  EXPECT_GE(landed->solve_ms, 0.0);
}

TEST(WindowScheduler, LandWithoutPendingSolveGivesNothing) {
  RecordingSolver solver;
  WindowScheduler scheduler(solver.Get(), true);
  double wait_ms = -1.0;
  EXPECT_EQ(scheduler.Land(&wait_ms), nullptr);
  EXPECT_EQ(wait_ms, 0.0);
  EXPECT_EQ(solver.calls, 0);
}

TEST(WindowScheduler, OneSolveAtATime) {
  RecordingSolver solver;
  WindowScheduler scheduler(solver.Get(), false);
  scheduler.Start(std::make_unique<WindowSolve>(), 1);
  EXPECT_THROW(scheduler.Start(std::make_unique<WindowSolve>(), 2), std::logic_error);
}

TEST(WindowScheduler, LandRethrowsWhatTheBackgroundSolveThrew) {
  WindowScheduler scheduler(
      [](WindowProblem*) -> WindowSolveSummary { throw std::runtime_error("solver failed"); },
      true);
  scheduler.Start(std::make_unique<WindowSolve>(), 1);
  double wait_ms = 0.0;
  EXPECT_THROW(scheduler.Land(&wait_ms), std::runtime_error);
}

}  // namespace
}  // namespace stereovo
