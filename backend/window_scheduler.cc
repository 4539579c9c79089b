#include "backend/window_scheduler.h"

#include <stdexcept>
#include <utility>

#include "core/util/stage_timer.h"
#include "core/util/thread_attributes.h"

namespace stereovo {

WindowScheduler::WindowScheduler(Solver solver, bool in_background)
    : solver_(std::move(solver)), in_background_(in_background) {}

WindowScheduler::~WindowScheduler() {
  if (running_.valid()) running_.wait();
}

void WindowScheduler::Start(std::unique_ptr<WindowSolve> solve, size_t due_frame) {
  if (pending_) throw std::logic_error("WindowScheduler::Start: a solve is still pending");
  pending_ = std::move(solve);
  due_frame_ = due_frame;
  WindowSolve* raw = pending_.get();
  auto run = [this, raw] {
    Stopwatch watch;
    raw->summary = solver_(&raw->problem);
    raw->solve_ms = watch.ElapsedMs();
  };
  if (in_background_) {
    running_ = std::async(std::launch::async, [run] {
      NameCurrentThread("window-solve");
      run();
    });
  } else {
    run();
  }
}

std::unique_ptr<WindowSolve> WindowScheduler::Land(double* wait_ms) {
  *wait_ms = 0.0;
  if (!pending_) return nullptr;
  Stopwatch wait;
  if (running_.valid()) running_.get();
  *wait_ms = wait.ElapsedMs();
  return std::move(pending_);
}

}  // namespace stereovo
