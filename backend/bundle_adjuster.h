#pragma once

#include <array>
#include <string>

#include "backend/bundle_options.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"
#include "core/util/enum_names.h"

namespace stereovo {

// The linear solver of the reduced camera system (landmarks eliminated by the Schur complement).
enum class SchurSolver { kAuto, kSparseSchur, kDenseSchur };
constexpr std::array<EnumName<SchurSolver>, 3> EnumNames(SchurSolver) {
  return {{{SchurSolver::kAuto, "auto"},
           {SchurSolver::kSparseSchur, "sparse_schur"},
           {SchurSolver::kDenseSchur, "dense_schur"}}};
}

// What a caller of SolveBundle() decides beyond its BundleOptions: the sliding-window optimizer
// and the batch refiner set these from their own options.
struct BundleSolveSettings {
  double max_solver_time_s = 0.0;  // <= 0: no time limit (the only bit-reproducible choice)
  // When no keyframe with observations is marked fixed, the first such keyframe is held constant:
  // a bundle adjustment without a fixed pose has a free 6-dof gauge. This holds it fixed also
  // when others are.
  bool fix_first_keyframe = false;
  // Landmarks with a stereo observation are parametrised by their first such keyframe's pixel
  // and measured disparity (backend/host_disparity_landmark.h) instead of a world point. Not
  // with the alignment residual, whose measurement is a camera-frame point.
  bool host_disparity_landmarks = false;
  // kAuto: DENSE_SCHUR for up to dense_schur_max_poses free keyframes, else SPARSE_SCHUR
  // (SuiteSparse, else Eigen sparse). 20 is the window's (7 free keyframes by default): dense was
  // the faster at 7 on a synthetic window, sparse at 29. The batch refiner passes its own
  // threshold (backend.batch.dense_schur_max_keyframes), measured on its larger blocks, where
  // dense stayed faster (docs/measurements.md, "Dense or sparse Schur").
  SchurSolver linear_solver = SchurSolver::kAuto;
  int dense_schur_max_poses = 20;
};

struct BundleSummary {
  // True when the solution was written back. False: the problem is left exactly as it was
  // (including outlier flags) and `message` says why.
  bool usable = false;
  bool converged = false;  // the last Ceres solve reported CONVERGENCE
  // A solve stopped on max_solver_time_s: the result depends on timing, and the chi-square
  // culling that would have followed was skipped (no outliers flagged from an unconverged state).
  bool hit_time_limit = false;
  double initial_cost = 0.0;  // Ceres cost at the start of the first solve
  double final_cost = 0.0;    // Ceres cost at the end of the last solve (inliers only)
  int iterations = 0;         // summed over all solves
  int num_solves = 0;
  double solve_time_s = 0.0;  // wall time of the whole call (building + solving + culling)
  int num_keyframes = 0;      // keyframes with at least one used observation
  int num_fixed_keyframes = 0;
  int num_landmarks = 0;          // landmarks with at least one used observation
  int num_observations_used = 0;  // inliers after the last solve
  int num_rejected_input = 0;     // newly flagged before solving: unknown ids, non-finite
                                  // values, or not in front of the camera
  int num_new_outliers = 0;       // newly flagged after solving (chi-square or depth)
  std::string message;
};

// The machinery shared by the sliding-window optimizer and the batch refiner: one stereo bundle
// adjustment over a WindowProblem with robust losses, optional 3D alignment residuals, Schur
// elimination of the landmarks and chi-square outlier culling. Callers use Optimize() or
// BatchRefiner, which validate the options.
BundleSummary SolveBundle(const StereoCamera& camera, const BundleOptions& options,
                          const BundleSolveSettings& settings, WindowProblem* problem);

}  // namespace stereovo
