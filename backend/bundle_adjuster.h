#pragma once

#include <array>
#include <string>

#include "backend/disparity_residual.h"
#include "backend/robust_loss.h"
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

// The machinery shared by the sliding-window optimizer and the batch refiner: one stereo bundle
// adjustment over a WindowProblem with robust losses, optional 3D alignment residuals, Schur
// elimination of the landmarks and chi-square outlier culling. Callers use Optimize() or
// BatchRefiner; the settings below are filled from their (validated) options.
struct BundleSettings {
  int max_iterations = 10;
  double max_solver_time_s = 0.0;  // <= 0: no time limit (the only bit-reproducible choice)
  RobustLoss loss = RobustLoss::kHuber;
  double loss_scale = 2.7955;  // sigma units
  bool use_alignment_residual = false;
  double alignment_weight = 1.0;
  double alignment_min_disparity_px = 1.0;  // below this, no alignment residual (depth unusable)
  double chi2_stereo = 7.815;               // 95 %, 3 dof
  double chi2_mono = 5.991;                 // 95 %, 2 dof
  int outlier_rounds = 1;
  int refine_iterations_after_culling = 5;
  int num_threads = 1;
  double min_landmark_depth = 0.1;  // metres in the observing camera
  double max_landmark_depth = 200.0;
  // When no keyframe with observations is marked fixed, hold the first such keyframe constant:
  // a bundle adjustment without a fixed pose has a free 6-dof gauge.
  bool fix_first_keyframe = false;  // hold the first keyframe (vector order) fixed regardless
  // Landmarks with a stereo observation are parametrised by their first such keyframe's pixel
  // and measured disparity (backend/host_disparity_landmark.h) instead of a world point. Not
  // with the alignment residual, whose measurement is a camera-frame point.
  bool host_disparity_landmarks = false;
  // The third residual of a stereo observation (backend/disparity_residual.h), and with
  // kDisparity the disparity's sigma over the keypoint's.
  StereoResidual stereo_residual = StereoResidual::kDisparity;
  double disparity_sigma_ratio = 1.0;
  // kAuto: DENSE_SCHUR for up to dense_schur_max_poses free keyframes (a small reduced camera
  // system, where the sparse factorisation's set-up dominates), else SPARSE_SCHUR (SuiteSparse,
  // else Eigen sparse). 20 lies between a window, where dense is faster, and a 30-keyframe batch,
  // where sparse is (docs/measurements.md, "Dense or sparse Schur").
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

BundleSummary SolveBundle(const StereoCamera& camera, const BundleSettings& settings,
                          WindowProblem* problem);

}  // namespace stereovo
