#pragma once

#include <memory>
#include <string>
#include <vector>

#include "backend/odometry_options.h"
#include "core/camera.h"
#include "core/se3.h"
#include "core/stage_timer.h"
#include "core/stereo_frame.h"
#include "frontend/frontend.h"

namespace stereovo {

// What happened to one input frame.
struct FrameStatus {
  bool tracked = false;  // false: lost, the pose is the constant-velocity prediction
  bool keyframe = false;
  int inliers = 0;
  std::string note;
};

// The odometry pipeline: frames go in one at a time, every frame gets a pose. In `pnp` mode the
// frontend tracks against the map points of the reference keyframe; in `ba` mode the keyframes
// and their landmarks are also refined by the sliding-window backend.
class Odometry {
 public:
  Odometry(const StereoCamera& camera, const OdometryOptions& options);
  ~Odometry();

  FrameStatus ProcessFrame(const StereoFrame& frame, StageTimes* times = nullptr);
  // Ends the run: the backend's last window solve and, with options.refine, the batch refinement.
  void Finish();

  // Poses T_w_c of every processed frame (the first is the identity). Frames are stored relative
  // to their reference keyframe, so backend refinements of keyframes carry over to them.
  std::vector<Pose> Poses() const;
  size_t num_frames() const { return frames_.size(); }
  int lost_frames() const { return lost_frames_; }
  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  const OdometryOptions& options() const { return options_; }

 private:
  struct Keyframe {
    int frame_index = 0;
    Pose T_w_c = Pose::Identity();
    std::vector<MapPoint> points;  // map points created at this keyframe
    int tracked_at_creation = 0;
  };
  struct FrameRecord {
    int keyframe = -1;  // reference keyframe index, -1 before the first keyframe exists
    Pose T_kf_c = Pose::Identity();
    Pose T_w_c_fallback = Pose::Identity();  // used when keyframe < 0
  };

  void AddKeyframe(int frame_index, const Pose& T_w_c, const StereoFeatures& features,
                   int tracked);
  bool NeedKeyframe(const TrackingResult& tracking, const Pose& T_w_c) const;
  void RecordPose(const Pose& T_w_c);
  Pose CurrentPose(size_t frame) const;

  StereoCamera camera_;
  OdometryOptions options_;
  Frontend frontend_;
  std::vector<Keyframe> keyframes_;
  std::vector<FrameRecord> frames_;
  Pose velocity_ = Pose::Identity();  // T_c(k)_c(k-1) of the last tracked step
  int lost_frames_ = 0;
  int next_point_id_ = 0;
};

}  // namespace stereovo
