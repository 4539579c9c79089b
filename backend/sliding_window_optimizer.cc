#include "backend/sliding_window_optimizer.h"

#include <cmath>

#include "core/util/error.h"

namespace stereovo {

void WindowOptimizerOptions::Validate() const {
  bundle.Validate();
  if (!std::isfinite(max_solver_time_s)) {
    ThrowOptionError(&max_solver_time_s, "must be finite (<= 0 disables the limit)");
  }
}

WindowSolveSummary Optimize(const StereoCamera& camera, const WindowOptimizerOptions& options,
                            WindowProblem* problem) {
  options.Validate();
  BundleSolveSettings settings;
  settings.max_solver_time_s = options.max_solver_time_s;
  settings.host_disparity_landmarks = options.host_disparity_landmarks;
  return SolveBundle(camera, options.bundle, settings, problem);
}

}  // namespace stereovo
