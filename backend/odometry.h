#pragma once

#include <memory>
#include <vector>

#include "backend/block_refinement.h"
#include "backend/disparity_offset.h"
#include "backend/frame_trajectory.h"
#include "backend/keyframe_policy.h"
#include "backend/loop_closer.h"
#include "backend/loop_keyframes.h"
#include "backend/motion_model.h"
#include "backend/odometry_options.h"
#include "backend/window_map.h"
#include "backend/window_scheduler.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/util/stage_timer.h"
#include "frontend/frontend.h"

namespace stereovo {

// Run totals of the window solves, the batch refinement's so far, and the disparity offset
// estimated so far, for reports.
struct BackendStats {
  int window_solves = 0;
  int failed_solves = 0;
  int outliers_removed = 0;
  bool refined = false;  // the batch refinement ran (refine.blocks > 0)
  BlockRefinementStats refine;
  DisparityOffsetEstimate disparity_offset;
  LoopClosureStats loops;  // loops.ran: the loop closer ran (ba, refine, loops.enable)
  // The refinement again after the loops' pose graph (loops.refine; blocks == 0: not run).
  BlockRefinementStats loops_refine;
};

// The odometry pipeline: frames go in one at a time and every frame gets a pose.
//   pnp: the frontend tracks against the landmarks of the newest keyframe (frontend only).
//   ba:  landmarks carry tracks over the keyframes of a sliding window, whose poses and points
//        a Ceres bundle adjustment refines after every new keyframe.
// Frames are stored relative to their reference keyframe, so refinements carry over to them.
class Odometry {
 public:
  Odometry(const StereoCamera& camera, const OdometryOptions& options);
  ~Odometry();

  // Tracks the next frame, from its features extracted with frontend().Extract() (which may
  // run ahead, on other threads: it depends on the frame only), and gives it a pose: a lost
  // frame keeps the constant-velocity prediction and counts in lost_frames().
  void ProcessFeatures(const StereoFeatures& features, StageTimes* times = nullptr);
  const Frontend& frontend() const { return frontend_; }
  // Ends the run: waits for a window solve still running; with options.refine (ba), refines the
  // keyframes the batch refinement has not refined yet (blocks of keyframes that left the window
  // were refined during the run, see backend/block_refinement.h); with options.loops.enable too,
  // then closes the loops of the run (backend/loop_closer.h).
  void Finish();
  // The loops accepted by Finish() (ba with refine and loops.enable).
  const std::vector<LoopClosure>& loops() const { return loops_; }

  // Poses T_w_c of every processed frame (the first is the identity); call after Finish().
  std::vector<Pose> Poses() const { return trajectory_.Poses(map_); }
  size_t num_frames() const { return trajectory_.size(); }
  int lost_frames() const { return lost_frames_; }
  int num_keyframes() const { return map_.num_keyframes(); }
  size_t num_landmarks() const { return map_.num_landmarks(); }
  const BackendStats& backend_stats() const { return stats_; }
  const OdometryOptions& options() const { return options_; }

 private:
  bool ba() const { return options_.mode == OdometryMode::kBa; }
  void StartMap(int index, const StereoFeatures& features);
  void AddKeyframe(int index, const Pose& T_w_c, const StereoFeatures& features,
                   const std::vector<WindowMap::Track>& tracks, bool anchor);
  void StartWindowSolve(int index, StageTimes* times);
  // Per feature, the offset its u_right is corrected by: the disparity offset, less the right
  // image's motion over the time offset (points moving at `velocity`); empty when both are 0.
  std::vector<double> AppliedOffsets(const StereoFeatures& measured,
                                     const Eigen::Matrix<double, 6, 1>& velocity) const;
  void LandWindowSolve(StageTimes* times);
  bool closes_loops() const { return refinement_ && options_.loops.enable; }
  // ... and refines the run again with them (LoopOptions::refine).
  bool refines_loops() const {
    return ba() && options_.refine && options_.loops.enable && options_.loops.refine;
  }
  // Closes the loops of the refined run and moves the keyframes by the pose graph's correction;
  // with refines_loops(), then refines the run again from `window_state` (the map before the
  // first pass wrote its result), guided by the graph's poses and the loops' landmarks.
  void CloseRunLoops(const WindowMap::Geometry& window_state);

  StereoCamera camera_;
  OdometryOptions options_;
  Frontend frontend_;
  WindowMap map_;
  FrameTrajectory trajectory_;
  ConstantVelocityModel motion_;
  KeyframePolicy keyframe_policy_;
  int lost_frames_ = 0;
  int keyframes_since_solve_ = 0;
  double previous_timestamp_ = 0.0;
  std::vector<double> applied_offsets_;  // of the frame being processed (AppliedOffsets)
  // WindowKeyframe::point_velocity of the frame being processed, from its tracked step
  Eigen::Matrix<double, 6, 1> frame_velocity_ = Eigen::Matrix<double, 6, 1>::Zero();
  BackendStats stats_;
  DisparityOffsetTracker disparity_offset_;
  std::unique_ptr<BlockRefinement> refinement_;  // ba with options.refine
  std::vector<LoopKeyframe> loop_keyframes_;     // by keyframe id, while closes_loops()
  std::vector<LoopClosure> loops_;
  WindowScheduler window_scheduler_;  // declared last: joins a running solve before the rest goes
};

}  // namespace stereovo
