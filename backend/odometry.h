#pragma once

#include <future>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "backend/odometry_options.h"
#include "backend/sliding_window_optimizer.h"
#include "backend/window_problem.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/io/stereo_frame.h"
#include "core/util/stage_timer.h"
#include "frontend/frontend.h"

namespace stereovo {

// What happened to one input frame.
struct FrameStatus {
  bool tracked = false;  // false: lost, the pose is the constant-velocity prediction
  bool keyframe = false;
  int inliers = 0;
  std::string note;
};

// Summary of the last window solve and of the offline refinement, for reports.
struct BackendStats {
  int window_solves = 0;
  int failed_solves = 0;
  int outliers_removed = 0;
  bool refined = false;
  double refine_initial_cost = 0.0;
  double refine_final_cost = 0.0;
  double refine_seconds = 0.0;
  int refine_keyframes = 0;
  int refine_landmarks = 0;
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

  FrameStatus ProcessFrame(const StereoFrame& frame, StageTimes* times = nullptr);
  // The same for a frame whose features were already extracted with frontend().Extract()
  // (which may run ahead, on other threads: it depends on the frame only).
  FrameStatus ProcessFeatures(const StereoFeatures& features, StageTimes* times = nullptr);
  const Frontend& frontend() const { return frontend_; }
  // Ends the run: waits for a window solve still running; with options.refine (ba), the batch
  // bundle adjustment over all keyframes.
  void Finish();

  // Poses T_w_c of every processed frame (the first is the identity); call after Finish().
  std::vector<Pose> Poses() const;
  size_t num_frames() const { return frames_.size(); }
  int lost_frames() const { return lost_frames_; }
  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  size_t num_landmarks() const { return landmarks_.size(); }
  const BackendStats& backend_stats() const { return stats_; }
  const OdometryOptions& options() const { return options_; }

 private:
  struct Observation {
    int keyframe = 0;
    Eigen::Vector3d uvu;  // u_left, v, u_right (< 0: no stereo match)
    double sigma_px = 1.0;
  };
  struct Landmark {
    Eigen::Vector3d p_w;
    cv::Mat descriptor;
    int octave = 0;
    std::vector<Observation> observations;  // in the window
    int track_length = 1;                   // observations ever added (outliers included)
  };
  struct Keyframe {
    int frame_index = 0;
    Pose T_w_c = Pose::Identity();
    int tracked_at_creation = 0;
    bool anchor = false;  // started after tracking loss: held fixed, it has no link to the past
  };
  // One window solve: the problem built from the map, solved (possibly on a second thread),
  // then applied to the map by ApplyWindowSolve().
  struct WindowJob {
    WindowProblem problem;
    int start = 0;                            // first keyframe of the window
    std::vector<Pose> T_w_c_before;           // window keyframe poses when the job was built
    int first_new_landmark = 0;               // landmarks from this id on were created later
    size_t apply_at_frame = 0;                // applied before tracking this frame at the latest
    std::vector<std::pair<int, int>> riders;  // left out, move with keyframe: (id, keyframe)
    WindowSolveSummary summary;
    double build_ms = 0.0;
    double solve_ms = 0.0;
  };
  struct FrameRecord {
    int keyframe = -1;  // reference keyframe, -1 before the first keyframe exists
    Pose T_kf_c = Pose::Identity();
    Pose T_w_c_fallback = Pose::Identity();  // used when keyframe < 0
  };

  bool ba() const { return options_.mode == OdometryMode::kBa; }
  std::vector<MapPoint> TrackingMap() const;
  void AddKeyframe(int frame_index, const Pose& T_w_c, const StereoFeatures& features,
                   const std::vector<Match>& tracked, const std::vector<MapPoint>& map,
                   bool anchor);
  bool NeedKeyframe(const TrackingResult& tracking, const Pose& T_w_c) const;
  void OptimizeWindow(StageTimes* times);
  void ApplyWindowSolve(StageTimes* times);
  void SlideWindow();
  void RecordPose(const Pose& T_w_c);
  Pose CurrentPose(size_t frame) const;
  int WindowStart() const;

  StereoCamera camera_;
  OdometryOptions options_;
  Frontend frontend_;
  std::vector<Keyframe> keyframes_;
  std::map<int, Landmark> landmarks_;  // ordered: iteration order (and so results) deterministic
  // With options.refine: what left the window, kept for the batch adjustment.
  std::map<int, Eigen::Vector3d> archived_points_;
  std::vector<std::pair<int, Observation>> archived_observations_;
  std::vector<FrameRecord> frames_;
  Pose velocity_ = Pose::Identity();  // T_c(k)_c(k-1) of the last tracked step
  int lost_frames_ = 0;
  int next_landmark_id_ = 0;
  int keyframes_since_solve_ = 0;
  BackendStats stats_;
  std::unique_ptr<WindowJob> pending_window_;
  std::future<void> pending_solve_;  // declared last: destroyed (joined) before what it uses
};

}  // namespace stereovo
