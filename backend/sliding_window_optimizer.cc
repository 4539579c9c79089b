#include "backend/sliding_window_optimizer.h"

#include <cmath>

#include "backend/bundle_options.h"

namespace stereovo {

void WindowOptimizerOptions::Validate() const {
  ValidateBundleOptions(*this, "backend.");
  if (!std::isfinite(max_solver_time_s)) {
    ThrowConfigError("backend.max_solver_time_s", "must be finite (<= 0 disables the limit)");
  }
}

WindowSolveSummary Optimize(const StereoCamera& camera, const WindowOptimizerOptions& options,
                            WindowProblem* problem) {
  options.Validate();
  BundleSettings s = ToBundleSettings(options);
  s.max_solver_time_s = options.max_solver_time_s;
  s.fix_first_keyframe = false;
  s.host_disparity_landmarks = options.host_disparity_landmarks;
  return SolveBundle(camera, s, problem);
}

}  // namespace stereovo
