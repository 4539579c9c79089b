#include "backend/odometry.h"

#include <algorithm>
#include <memory>
#include <set>

#include "backend/batch_refiner.h"
#include "backend/sliding_window_optimizer.h"
#include "core/util/thread_attributes.h"

namespace stereovo {

namespace {

// Per-frame RANSAC seed from the run seed and the frame index (splitmix64).
uint64_t FrameSeed(uint64_t seed, int frame) {
  uint64_t z = seed + 0x9E3779B97F4A7C15ULL * static_cast<uint64_t>(frame + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

Eigen::Vector3d Measurement(const StereoFeatures& features, size_t i) {
  const cv::KeyPoint& kp = features.left.keypoints[i];
  return {kp.pt.x, kp.pt.y, features.HasDepth(i) ? features.u_right[i] : -1.0};
}

}  // namespace

Odometry::Odometry(const StereoCamera& camera, const OdometryOptions& options)
    : camera_(camera), options_(options), frontend_(camera, options.frontend) {
  options_.Validate();
  // The 3D alignment residual repeats the stereo measurement in 3D, linearised: it is used only
  // for points within the depth trusted for translation (z <= max_depth_baselines * b, i.e.
  // disparity >= fx / max_depth_baselines), where that linearisation holds. Measured on the
  // synthetic drive (exact ground truth): all depths t_err 0.40 %, trusted only 0.30 %, none
  // 0.20 %; on KITTI 06 ATE 0.038 / 0.044 / 0.052 m.
  const double trusted_disparity = camera.fx / options_.frontend.stereo.max_depth_baselines;
  for (double* d : {&options_.optimizer.alignment_min_disparity_px,
                    &options_.batch.alignment_min_disparity_px}) {
    *d = std::max(*d, trusted_disparity);
  }
}

Odometry::~Odometry() = default;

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

int Odometry::WindowStart() const {
  return std::max(0, static_cast<int>(keyframes_.size()) - options_.window.size);
}

std::vector<MapPoint> Odometry::TrackingMap() const {
  std::vector<MapPoint> map;
  map.reserve(landmarks_.size());
  for (const auto& [id, lm] : landmarks_) {
    MapPoint mp;
    mp.id = id;
    mp.p_w = lm.p_w;
    mp.descriptor = lm.descriptor;
    mp.octave = lm.octave;
    map.push_back(std::move(mp));
  }
  return map;
}

void Odometry::AddKeyframe(int frame_index, const Pose& T_w_c, const StereoFeatures& features,
                           const std::vector<Match>& tracked, const std::vector<MapPoint>& map,
                           bool anchor) {
  const int k = static_cast<int>(keyframes_.size());
  Keyframe kf;
  kf.frame_index = frame_index;
  kf.T_w_c = T_w_c;
  kf.anchor = anchor;
  keyframes_.push_back(kf);

  std::vector<bool> used(features.size(), false);
  if (ba()) {
    // Tracked features extend the tracks of their landmarks.
    for (const Match& m : tracked) {
      auto it = landmarks_.find(map[m.first].id);
      if (it == landmarks_.end()) continue;
      const size_t f = static_cast<size_t>(m.second);
      ++it->second.track_length;
      it->second.observations.push_back(
          {k, Measurement(features, f), frontend_.Sigma(features.left.keypoints[f].octave)});
      it->second.descriptor = features.left.descriptors.row(m.second);  // latest appearance
      it->second.octave = features.left.keypoints[f].octave;
      used[f] = true;
    }
  } else {
    // Frontend only: the map is the newest keyframe's stereo points.
    landmarks_.clear();
  }
  for (size_t i = 0; i < features.size(); ++i) {
    if (used[i] || !features.HasDepth(i)) continue;
    Landmark lm;
    lm.p_w = T_w_c * features.points[i];
    lm.descriptor = features.left.descriptors.row(static_cast<int>(i));
    lm.octave = features.left.keypoints[i].octave;
    lm.observations.push_back({k, Measurement(features, i), frontend_.Sigma(lm.octave)});
    landmarks_.emplace(next_landmark_id_++, std::move(lm));
  }
}

bool Odometry::NeedKeyframe(const TrackingResult& tracking, const Pose& T_w_c) const {
  const Keyframe& ref = keyframes_.back();
  const KeyframeOptions& k = options_.keyframes;
  const int tracked = static_cast<int>(tracking.inlier_matches.size());
  // The current frame is already recorded: it is frames_.size() - 1.
  const int frames_since = static_cast<int>(frames_.size()) - 1 - ref.frame_index;
  const double moved = (T_w_c.translation() - ref.T_w_c.translation()).norm();
  return tracked < k.min_tracked || tracked < k.min_tracked_ratio * ref.tracked_at_creation ||
         frames_since >= k.max_frames_between || moved >= k.max_distance_m;
}

void Odometry::OptimizeWindow(StageTimes* times) {
  ApplyWindowSolve(times);  // the previous solve lands first: this one starts from its result
  Stopwatch watch;
  const int start = WindowStart();
  const int end = static_cast<int>(keyframes_.size());
  if (end - start < 2) return;
  auto job = std::make_unique<WindowJob>();
  job->start = start;
  job->first_new_landmark = next_landmark_id_;
  job->apply_at_frame =
      frames_.size() - 1 + static_cast<size_t>(options_.window.apply_after_frames);
  WindowProblem& problem = job->problem;
  for (int k = start; k < end; ++k) {
    WindowKeyframe wk;
    wk.id = k;
    wk.T_c_w = keyframes_[k].T_w_c.inverse();
    wk.fixed = k < start + options_.window.fixed_keyframes || keyframes_[k].anchor;
    problem.keyframes.push_back(wk);
    job->T_w_c_before.push_back(keyframes_[k].T_w_c);
  }
  // A landmark with a single stereo observation in the window is left out: its point alone
  // absorbs that residual (its Schur complement adds nothing to the poses), so it only costs
  // time. It moves rigidly with its keyframe instead, which is where the solve would put it.
  for (const auto& [id, lm] : landmarks_) {
    int in_window_count = 0;
    const Observation* last = nullptr;
    for (const Observation& o : lm.observations) {
      if (o.keyframe < start) continue;
      ++in_window_count;
      last = &o;
    }
    if (in_window_count == 0) continue;
    if (in_window_count == 1 && last->uvu.z() >= 0.0) {
      job->riders.emplace_back(id, last->keyframe);
      continue;
    }
    for (const Observation& o : lm.observations) {
      if (o.keyframe < start) continue;
      StereoObservation so;
      so.keyframe_id = o.keyframe;
      so.landmark_id = id;
      so.uvu = o.uvu;
      so.sigma_px = o.sigma_px;
      problem.observations.push_back(so);
    }
    problem.landmarks.push_back({id, lm.p_w, false});
  }
  job->build_ms = watch.ElapsedMs();
  // The solve reads and writes only the job, so it can run on a second thread while the next
  // frames are tracked against the map as it is. Its result is applied before tracking frame
  // apply_at_frame, or when the next solve starts, or at Finish(), whichever comes first: fixed
  // points in the frame sequence, so the trajectory is the same, bit for bit, whether it ran
  // there or inline (frontend.threads 1).
  WindowJob* raw = job.get();
  auto solve = [this, raw] {
    Stopwatch solve_watch;
    raw->summary = Optimize(camera_, options_.optimizer, &raw->problem);
    raw->solve_ms = solve_watch.ElapsedMs();
  };
  pending_window_ = std::move(job);
  if (options_.frontend.threads > 1) {
    pending_solve_ = std::async(std::launch::async, [solve] {
      NameCurrentThread("window-solve");
      solve();
    });
  } else {
    solve();
  }
}

void Odometry::ApplyWindowSolve(StageTimes* times) {
  if (!pending_window_) return;
  Stopwatch wait;
  if (pending_solve_.valid()) pending_solve_.get();  // rethrows what the solve threw
  const double wait_ms = wait.ElapsedMs();
  std::unique_ptr<WindowJob> job = std::move(pending_window_);
  Stopwatch watch;
  const WindowProblem& problem = job->problem;
  ++stats_.window_solves;
  if (!job->summary.usable) {
    ++stats_.failed_solves;
  } else {
    const int newest = job->start + static_cast<int>(problem.keyframes.size()) - 1;
    // What the solve moved, per window keyframe: T_w_c(after) * T_w_c(before)^-1.
    std::vector<Pose> moved;
    for (size_t i = 0; i < problem.keyframes.size(); ++i) {
      moved.push_back(problem.keyframes[i].T_c_w.inverse() * job->T_w_c_before[i].inverse());
    }
    for (const auto& [id, k] : job->riders) {
      auto it = landmarks_.find(id);
      if (it != landmarks_.end())
        it->second.p_w = moved[static_cast<size_t>(k - job->start)] * it->second.p_w;
    }
    for (const WindowKeyframe& wk : problem.keyframes) {
      keyframes_[wk.id].T_w_c = wk.T_c_w.inverse();
    }
    // Keyframes and landmarks created while the solve ran hang off the newest solved keyframe:
    // they follow it rigidly (the next solve refines them).
    const Pose& follow = moved.back();
    for (int k = newest + 1; k < static_cast<int>(keyframes_.size()); ++k) {
      keyframes_[k].T_w_c = follow * keyframes_[k].T_w_c;
    }
    for (auto it = landmarks_.lower_bound(job->first_new_landmark); it != landmarks_.end(); ++it) {
      it->second.p_w = follow * it->second.p_w;
    }
    for (const WindowLandmark& wl : problem.landmarks) {
      auto it = landmarks_.find(wl.id);
      if (it != landmarks_.end()) {
        it->second.p_w = wl.p_w;
      } else if (auto a = archived_points_.find(wl.id); a != archived_points_.end()) {
        a->second = wl.p_w;  // left the window since; refinement starts from the solved point
      }
    }
    // Drop outlier observations still held (an observation is its landmark and keyframe).
    for (const StereoObservation& o : problem.observations) {
      if (!o.outlier) continue;
      auto it = landmarks_.find(o.landmark_id);
      if (it == landmarks_.end()) continue;
      auto& obs = it->second.observations;
      auto hit = std::find_if(obs.begin(), obs.end(),
                              [&](const Observation& x) { return x.keyframe == o.keyframe_id; });
      if (hit == obs.end()) continue;
      obs.erase(hit);
      ++stats_.outliers_removed;
      if (!obs.empty()) continue;
      // Observations archived before still need the point in the batch refinement.
      if (options_.refine && it->second.track_length > 1)
        archived_points_[it->first] = it->second.p_w;
      landmarks_.erase(it);
    }
  }
  if (times) {
    // backend: the work of the solve wherever it ran; backend_wait: how long the frame waited.
    times->Add("backend", job->build_ms + job->solve_ms + watch.ElapsedMs());
    times->Add("backend_wait", wait_ms);
  }
}

void Odometry::SlideWindow() {
  // Observations of keyframes leaving the window go, and so do landmarks left without any;
  // with refinement on, both are archived for the batch adjustment, except landmarks seen by a
  // single keyframe: they cannot constrain any pose (their point absorbs the residual).
  const int start = std::max(0, static_cast<int>(keyframes_.size()) + 1 - options_.window.size);
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    auto& obs = it->second.observations;
    auto keep = std::stable_partition(obs.begin(), obs.end(),
                                      [&](const Observation& o) { return o.keyframe >= start; });
    const bool single = it->second.track_length < 2;
    if (options_.refine && !single) {
      for (auto o = keep; o != obs.end(); ++o) archived_observations_.emplace_back(it->first, *o);
    }
    obs.erase(keep, obs.end());
    if (obs.empty()) {
      if (options_.refine && !single) archived_points_[it->first] = it->second.p_w;
      it = landmarks_.erase(it);
    } else {
      ++it;
    }
  }
}

FrameStatus Odometry::ProcessFrame(const StereoFrame& frame, StageTimes* times) {
  return ProcessFeatures(frontend_.Extract(frame, times), times);
}

FrameStatus Odometry::ProcessFeatures(const StereoFeatures& features, StageTimes* times) {
  FrameStatus status;
  const int index = static_cast<int>(frames_.size());
  if (pending_window_ && static_cast<size_t>(index) >= pending_window_->apply_at_frame) {
    ApplyWindowSolve(times);
  }
  const int min_points = options_.frontend.motion.min_inliers;

  if (keyframes_.empty()) {
    // Start (or keep waiting for) the first keyframe at the identity.
    const Pose T_w_c = index == 0 ? Pose::Identity() : CurrentPose(frames_.size() - 1);
    RecordPose(T_w_c);
    if (index > 0) ++lost_frames_;
    status.tracked = index == 0;
    if (features.CountWithDepth() >= min_points) {
      AddKeyframe(index, T_w_c, features, {}, {}, false);
      frames_.back() = FrameRecord{0, Pose::Identity(), Pose::Identity()};
      status.keyframe = true;
    }
    return status;
  }

  const Pose T_w_prev = CurrentPose(frames_.size() - 1);
  const Pose predicted_T_c_w = velocity_ * T_w_prev.inverse();
  const std::vector<MapPoint> map = TrackingMap();
  const TrackingResult tracking =
      frontend_.Track(features, map, predicted_T_c_w, FrameSeed(options_.seed, index), times);

  Pose T_w_c;
  if (tracking.ok) {
    T_w_c = tracking.T_c_w.inverse();
    velocity_ = tracking.T_c_w * T_w_prev;
    status.tracked = true;
    status.inliers = static_cast<int>(tracking.inlier_matches.size());
    Keyframe& ref = keyframes_.back();
    if (ref.tracked_at_creation == 0) ref.tracked_at_creation = status.inliers;
  } else {
    // Lost: keep the constant-velocity prediction; re-initialise from this pair if it can.
    T_w_c = predicted_T_c_w.inverse();
    ++lost_frames_;
    status.note = tracking.failure;
  }
  RecordPose(T_w_c);

  const bool reinit = !tracking.ok && features.CountWithDepth() >= min_points;
  if (reinit || (tracking.ok && NeedKeyframe(tracking, T_w_c))) {
    if (ba()) SlideWindow();
    AddKeyframe(index, T_w_c, features, tracking.inlier_matches, map, reinit);
    frames_.back().keyframe = static_cast<int>(keyframes_.size()) - 1;
    frames_.back().T_kf_c = Pose::Identity();
    status.keyframe = true;
    if (ba() && (reinit || ++keyframes_since_solve_ >= options_.window.solve_every)) {
      keyframes_since_solve_ = 0;
      OptimizeWindow(times);
    }
  }
  return status;
}

void Odometry::Finish() {
  ApplyWindowSolve(nullptr);
  if (!ba() || !options_.refine || keyframes_.size() < 2) return;
  Stopwatch watch;
  WindowProblem problem;
  for (int k = 0; k < static_cast<int>(keyframes_.size()); ++k) {
    problem.keyframes.push_back({k, keyframes_[k].T_w_c.inverse(), k == 0});
  }
  auto add_observation = [&](int id, const Observation& o) {
    StereoObservation so;
    so.keyframe_id = o.keyframe;
    so.landmark_id = id;
    so.uvu = o.uvu;
    so.sigma_px = o.sigma_px;
    problem.observations.push_back(so);
  };
  for (const auto& [id, o] : archived_observations_) add_observation(id, o);
  for (const auto& [id, p_w] : archived_points_) problem.landmarks.push_back({id, p_w, false});
  for (const auto& [id, lm] : landmarks_) {
    if (lm.track_length < 2) continue;  // seen by one keyframe: constrains no pose
    for (const Observation& o : lm.observations) add_observation(id, o);
    problem.landmarks.push_back({id, lm.p_w, false});
  }
  const BatchRefiner refiner(options_.batch);
  const BatchRefineSummary summary = refiner.Refine(camera_, &problem);
  if (summary.usable) {
    for (const WindowKeyframe& wk : problem.keyframes) keyframes_[wk.id].T_w_c = wk.T_c_w.inverse();
    for (const WindowLandmark& wl : problem.landmarks) {
      auto it = landmarks_.find(wl.id);
      if (it != landmarks_.end()) it->second.p_w = wl.p_w;
    }
  }
  stats_.refined = summary.usable;
  stats_.refine_initial_cost = summary.initial_cost;
  stats_.refine_final_cost = summary.final_cost;
  stats_.refine_seconds = watch.ElapsedMs() / 1000.0;
  stats_.refine_keyframes = static_cast<int>(problem.keyframes.size());
  stats_.refine_landmarks = static_cast<int>(problem.landmarks.size());
}

}  // namespace stereovo

