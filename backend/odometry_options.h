#pragma once

#include <array>
#include <cstdint>

#include "backend/batch_refiner.h"
#include "backend/sliding_window_optimizer.h"
#include "core/util/enum_names.h"
#include "frontend/frontend.h"

namespace stereovo {

// pnp: the frontend only | ba: with the sliding-window bundle adjustment.
enum class OdometryMode { kPnp, kBa };
constexpr std::array<EnumName<OdometryMode>, 2> EnumNames(OdometryMode) {
  return {{{OdometryMode::kPnp, "pnp"}, {OdometryMode::kBa, "ba"}}};
}

// When a tracked frame becomes a keyframe (its stereo points then extend the map).
struct KeyframeOptions {
  double min_tracked_ratio = 0.5;  // of the inliers the current reference had when created
  int min_tracked = 100;           // absolute floor of tracked inliers
  int max_frames_between = 1;   // 1: every tracked frame (most accurate on KITTI 06 and synthetic)
  double max_distance_m = 5.0;  // distance travelled since the reference keyframe

  void Validate() const;
};

// The sliding window of the `ba` mode.
struct WindowOptions {
  // Keyframes optimized together, and a window solve after every n-th keyframe (and after
  // tracking loss). Each keyframe takes part in size / solve_every solves. Measured in ba mode
  // (KITTI 06 ATE m; 200-frame synthetic drive t_err %, r_err deg/100 m; CPU s for KITTI 06):
  //   size 6, every 1: 0.039; 0.30, 0.27; 3.1    size 8, every 4: 0.037; 0.26, 0.17; 2.4
  //   size 6, every 3: 0.047; 0.27, 0.23; 2.4    size 10, every 5: 0.036; 0.27, 0.11; 2.5
  int size = 8;
  int fixed_keyframes = 1;  // the oldest ones held constant (the gauge)
  int solve_every = 4;
  // A solve runs on a second thread while the next frames are tracked; its result is applied
  // before tracking the frame this many frames after the keyframe that started it (or when the
  // next solve starts, if sooner). 1: before the very next frame. Deterministic for any value.
  // KITTI 06 ba ATE over seeds 1-4: 1 -> 0.037-0.043 m, 2 -> 0.044-0.049, 3 -> 0.047-0.060;
  // a longer lag lets the solve overlap more tracking (less waiting) at that cost.
  int apply_after_frames = 1;

  void Validate() const;
};

struct OdometryOptions {
  // Deterministic by default: a solver time budget would make results depend on machine load.
  // The 3D alignment residual is on at half weight. It is whitened by the covariance of the
  // *measured* point, which pulls landmarks towards the camera under disparity noise and
  // shrinks the trajectory: on a 150-frame synthetic drive (exact calibration, 1.5 grey-level
  // noise) the scale error is -0.04 % without it and -0.12 % with weight 1 (+0.01 % without
  // image noise).
  // On KITTI 06 that shrink offsets part of the +0.3 to +0.4 % scale that pnp and ba without
  // it show against the ground truth there (calibration), so the clip prefers weight 1. Measured, ba,
  // with the rematch of association.rematch_radius_px (clip ATE over seeds 1-4; 100-frame
  // synthetic drive seed 7, t_err at 10-40 m, pnp 0.164 %; 1000-frame replay of kitti-gt/00):
  //   weight 1:   0.035 m; 0.224 % (worse than pnp); t_err 0.185 %, ATE 0.277 m
  //   weight 0.5: 0.046 m; 0.147 %;                  t_err 0.145 %, ATE 0.237 m
  //   off:        0.053 m; 0.114 %
  OdometryOptions() {
    optimizer.max_solver_time_s = 0.0;
    optimizer.use_alignment_residual = true;
    optimizer.alignment_weight = 0.5;
    batch.use_alignment_residual = true;
    batch.alignment_weight = 0.5;
  }

  OdometryMode mode = OdometryMode::kBa;
  uint64_t seed = 1;
  bool refine = false;  // ba: batch bundle adjustment over all keyframes after the run
  FrontendOptions frontend;
  KeyframeOptions keyframes;
  WindowOptions window;
  WindowOptimizerOptions optimizer;
  BatchRefinerOptions batch;

  void Validate() const;
};

}  // namespace stereovo
