#pragma once

#include <cstddef>
#include <functional>
#include <future>
#include <memory>

#include "backend/sliding_window_optimizer.h"
#include "backend/window_map.h"

namespace stereovo {

// Runs one window solve at a time, inline or on a second thread, and hands it back when the
// frame it was scheduled for comes: a fixed point in the frame sequence, so results are the
// same, bit for bit, wherever and however fast the solve ran.
class WindowScheduler {
 public:
  using Solver = std::function<WindowSolveSummary(WindowProblem* problem)>;

  // in_background: solve on a second thread (else inside Start()).
  WindowScheduler(Solver solver, bool in_background);
  ~WindowScheduler();  // waits for a solve still running
  WindowScheduler(const WindowScheduler&) = delete;
  WindowScheduler& operator=(const WindowScheduler&) = delete;

  // Solves solve->problem, setting solve->summary and solve->solve_ms; it is due before
  // tracking frame `due_frame`. At most one solve is pending: Land() the previous one first.
  void Start(std::unique_ptr<WindowSolve> solve, size_t due_frame);
  bool pending() const { return pending_ != nullptr; }
  // Whether the pending solve must land before tracking `frame`.
  bool DueBefore(size_t frame) const { return pending_ && frame >= due_frame_; }
  // Waits for the pending solve (rethrowing what it threw) and hands it over; nullptr when none
  // is pending. *wait_ms: how long it waited.
  std::unique_ptr<WindowSolve> Land(double* wait_ms);

 private:
  Solver solver_;
  bool in_background_;
  std::unique_ptr<WindowSolve> pending_;
  size_t due_frame_ = 0;
  std::future<void> running_;  // declared last: destroyed (joined) before what it uses
};

}  // namespace stereovo
