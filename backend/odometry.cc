#include "backend/odometry.h"

#include <algorithm>

namespace stereovo {

namespace {
// Per-frame RANSAC seed from the run seed and the frame index (splitmix64).
uint64_t FrameSeed(uint64_t seed, int frame) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(frame + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}
}  // namespace

Odometry::Odometry(const StereoCamera& camera, const OdometryOptions& options)
    : camera_(camera), options_(options), frontend_(camera, options.frontend) {
  options_.Validate();
}

Odometry::~Odometry() = default;

void Odometry::Finish() {}

Pose Odometry::CurrentPose(size_t frame) const {
  const FrameRecord& r = frames_[frame];
  if (r.keyframe < 0) return r.T_w_c_fallback;
  return keyframes_[r.keyframe].T_w_c * r.T_kf_c;
}

std::vector<Pose> Odometry::Poses() const {
  std::vector<Pose> poses;
  poses.reserve(frames_.size());
  for (size_t i = 0; i < frames_.size(); ++i) poses.push_back(CurrentPose(i));
  return poses;
}

void Odometry::RecordPose(const Pose& T_w_c) {
  FrameRecord r;
  r.keyframe = keyframes_.empty() ? -1 : static_cast<int>(keyframes_.size()) - 1;
  if (r.keyframe >= 0) {
    r.T_kf_c = keyframes_.back().T_w_c.inverse() * T_w_c;
  } else {
    r.T_w_c_fallback = T_w_c;
  }
  frames_.push_back(r);
}

void Odometry::AddKeyframe(int frame_index, const Pose& T_w_c, const StereoFeatures& features,
                           int tracked) {
  Keyframe kf;
  kf.frame_index = frame_index;
  kf.T_w_c = T_w_c;
  for (size_t i = 0; i < features.size(); ++i) {
    if (!features.HasDepth(i)) continue;
    MapPoint mp;
    mp.id = next_point_id_++;
    mp.p_w = T_w_c * features.points[i];
    mp.descriptor = features.left.descriptors.row(static_cast<int>(i));
    mp.octave = features.left.keypoints[i].octave;
    kf.points.push_back(std::move(mp));
  }
  kf.tracked_at_creation = tracked;  // 0 until the first frame is tracked against it
  // Only the newest keyframe's points are tracked against; older ones free their memory.
  if (!keyframes_.empty()) std::vector<MapPoint>().swap(keyframes_.back().points);
  keyframes_.push_back(std::move(kf));
}

bool Odometry::NeedKeyframe(const TrackingResult& tracking, const Pose& T_w_c) const {
  const Keyframe& ref = keyframes_.back();
  const KeyframeOptions& k = options_.keyframes;
  const int tracked = static_cast<int>(tracking.inlier_matches.size());
  const int frames_since = static_cast<int>(frames_.size()) - ref.frame_index;
  const double moved = (T_w_c.translation() - ref.T_w_c.translation()).norm();
  return tracked < k.min_tracked || tracked < k.min_tracked_ratio * ref.tracked_at_creation ||
         frames_since >= k.max_frames_between || moved >= k.max_distance_m;
}

FrameStatus Odometry::ProcessFrame(const StereoFrame& frame, StageTimes* times) {
  FrameStatus status;
  const int index = static_cast<int>(frames_.size());
  const StereoFeatures features = frontend_.Extract(frame, times);

  if (index == 0) {
    RecordPose(Pose::Identity());
    if (features.CountWithDepth() >= options_.frontend.motion.min_inliers) {
      AddKeyframe(0, Pose::Identity(), features, 0);
      frames_.back().keyframe = 0;
      frames_.back().T_kf_c = Pose::Identity();
      status.keyframe = true;
    }
    status.tracked = true;
    return status;
  }

  const Pose T_w_prev = CurrentPose(frames_.size() - 1);
  const Pose predicted_T_c_w = velocity_ * T_w_prev.inverse();
  TrackingResult tracking;
  if (!keyframes_.empty()) {
    tracking = frontend_.Track(features, keyframes_.back().points, predicted_T_c_w,
                               FrameSeed(options_.seed, index), times);
  } else {
    tracking.failure = "no map yet";
  }

  Pose T_w_c;
  if (tracking.ok) {
    T_w_c = tracking.T_c_w.inverse();
    Keyframe& ref = keyframes_.back();
    if (ref.tracked_at_creation == 0) {
      ref.tracked_at_creation = static_cast<int>(tracking.inlier_matches.size());
    }
    velocity_ = tracking.T_c_w * T_w_prev;
    status.tracked = true;
    status.inliers = static_cast<int>(tracking.inlier_matches.size());
  } else {
    // Lost: keep the constant-velocity prediction, re-initialise from this pair if it can.
    T_w_c = predicted_T_c_w.inverse();
    ++lost_frames_;
    status.note = tracking.failure;
  }
  RecordPose(T_w_c);

  const bool reinit = !tracking.ok && features.CountWithDepth() >= options_.frontend.motion.min_inliers;
  if (reinit || (tracking.ok && NeedKeyframe(tracking, T_w_c))) {
    AddKeyframe(index, T_w_c, features, 0);
    frames_.back().keyframe = static_cast<int>(keyframes_.size()) - 1;
    frames_.back().T_kf_c = Pose::Identity();
    status.keyframe = true;
  }
  return status;
}

}  // namespace stereovo
