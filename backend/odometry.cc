#include "backend/odometry.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "backend/cost_functions.h"
#include "backend/loop_landmarks.h"
#include "backend/odometry_config.h"
#include "backend/sliding_window_optimizer.h"
#include "core/geometry/disparity_field.h"
#include "core/util/free_memory.h"
#include "core/util/seed_mixing.h"

namespace stereovo {

namespace {

// Per-frame RANSAC seed from the run seed and the frame index (splitmix64).
uint64_t FrameSeed(uint64_t seed, int frame) {
  return MixSeed(seed + kSeedIncrement * static_cast<uint64_t>(frame + 1));
}

// How static points move in the camera's frame (WindowKeyframe::point_velocity) when the camera
// made `step` (T_c(k)_c(k-1)) in dt seconds: p_k = R p_k-1 + t, so dp/dt = (log R / dt) x p + t /
// dt to first order. Zero without a positive dt.
Eigen::Matrix<double, 6, 1> PointVelocity(const Pose& step, double dt) {
  Eigen::Matrix<double, 6, 1> velocity = Eigen::Matrix<double, 6, 1>::Zero();
  if (!(dt > 0.0) || !std::isfinite(dt)) return velocity;
  const Eigen::AngleAxisd rotation(step.linear());
  velocity.head<3>() = rotation.angle() / dt * rotation.axis();
  velocity.tail<3>() = step.translation() / dt;
  return velocity;
}

// The tracked features as (landmark id, feature index); `matches` index `points`.
std::vector<WindowMap::Track> Tracks(const std::vector<Match>& matches,
                                     const std::vector<MapPoint>& points) {
  std::vector<WindowMap::Track> tracks;
  tracks.reserve(matches.size());
  for (const Match& m : matches) tracks.emplace_back(points[m.first].id, m.second);
  return tracks;
}

}  // namespace

Odometry::Odometry(const StereoCamera& camera, const OdometryOptions& options)
    : camera_(camera),
      options_(options.Resolved()),
      frontend_(camera, options_.frontend),
      map_(options_.window, options_.refine,
           [this](int octave) { return frontend_.Sigma(octave); }),
      keyframe_policy_(options_.keyframes),
      disparity_offset_(options_.disparity_offset, camera.baseline, camera.width, camera.height),
      window_scheduler_(
          [this](WindowProblem* problem) { return Optimize(camera_, options_.optimizer, problem); },
          options_.frontend.threads > 1) {
  ValidateOdometryOptions(options_);
  // The 3D alignment residual linearises the stereo measurement, which holds only within the
  // depth trusted for translation: disparity >= fx / max_depth_baselines.
  const double trusted_disparity = camera.fx / options_.frontend.stereo.max_depth_baselines;
  for (double* d : {&options_.optimizer.bundle.alignment_min_disparity_px,
                    &options_.batch.bundle.alignment_min_disparity_px}) {
    *d = std::max(*d, trusted_disparity);
  }
  if (ba() && options_.refine) {
    refinement_ = std::make_unique<BlockRefinement>(options_.batch, options_.frontend.threads > 1,
                                                    refines_loops());
  }
}

Odometry::~Odometry() = default;

void Odometry::ProcessFeatures(const StereoFeatures& measured, StageTimes* times) {
  const int index = static_cast<int>(trajectory_.size());
  if (window_scheduler_.DueBefore(index)) LandWindowSolve(times);
  // With an estimated disparity offset, the frame is tracked and mapped with corrected
  // disparities (the map keeps the measured ones, see WindowMap::AddKeyframe).
  const double dt = index > 0 ? measured.timestamp - previous_timestamp_ : 0.0;
  previous_timestamp_ = measured.timestamp;
  StereoFeatures corrected;
  const double offset = disparity_offset_.value();
  applied_offsets_ = AppliedOffsets(measured, PointVelocity(motion_.step(), dt));
  if (!applied_offsets_.empty()) {
    corrected = CorrectDisparityOffset(measured, applied_offsets_, camera_,
                                       options_.frontend.stereo.max_depth_baselines);
  }
  const StereoFeatures& features = applied_offsets_.empty() ? measured : corrected;
  if (map_.num_keyframes() == 0) {
    StartMap(index, features);
    return;
  }

  const Pose T_w_prev = trajectory_.T_w_c(index - 1, map_);
  const Pose predicted_T_c_w = motion_.Predict(T_w_prev);
  const std::vector<MapPoint> points = map_.TrackingPoints();
  const TrackingResult tracking =
      frontend_.Track(features, points, predicted_T_c_w, FrameSeed(options_.seed, index), times);
  // Lost: keep the constant-velocity prediction, and re-initialise from this pair if it can.
  const Pose T_w_c = tracking.ok ? tracking.T_c_w.inverse() : predicted_T_c_w.inverse();
  if (tracking.ok) motion_.Update(tracking.T_c_w, T_w_prev);
  frame_velocity_ = PointVelocity(motion_.step(), dt);
  lost_frames_ += tracking.ok ? 0 : 1;
  trajectory_.Append(T_w_c, map_);

  const bool reinit =
      !tracking.ok && features.CountWithDepth() >= options_.frontend.motion.min_inliers;
  // The rule for a large offset is about one being estimated: not a configured constant.
  keyframe_policy_.SetDisparityOffset(ba() && disparity_offset_.enabled() ? offset : 0.0);
  const int inliers = static_cast<int>(tracking.inlier_matches.size());
  const bool keyframe =
      reinit || (tracking.ok && keyframe_policy_.NeedKeyframe(index, T_w_c, inliers,
                                                              map_.newest_keyframe().T_w_c));
  if (!keyframe) return;
  AddKeyframe(index, T_w_c, features, Tracks(tracking.inlier_matches, points), reinit);
  if (ba() && (reinit || ++keyframes_since_solve_ >= options_.window.solve_every)) {
    StartWindowSolve(index, times);
  }
}

std::vector<double> Odometry::AppliedOffsets(const StereoFeatures& measured,
                                             const Eigen::Matrix<double, 6, 1>& velocity) const {
  const double offset = disparity_offset_.value();
  const double time_offset_ms = disparity_offset_.time_offset_ms();
  const double field_rows = disparity_offset_.field_rows_px();
  const double field_columns = disparity_offset_.field_columns_px();
  const bool field = field_rows != 0.0 || field_columns != 0.0;
  if (offset == 0.0 && time_offset_ms == 0.0 && !field) return {};
  std::vector<double> offsets(measured.size(), offset);
  if (field) {
    for (size_t i = 0; i < measured.size(); ++i) {
      const cv::Point2f& uv = measured.left.keypoints[i].pt;
      offsets[i] += DisparityFieldAt(camera_, field_rows, field_columns, uv.x, uv.y);
    }
  }
  if (time_offset_ms == 0.0) return offsets;
  const StereoIntrinsics intrinsics = StereoIntrinsics::From(camera_);
  for (size_t i = 0; i < measured.size(); ++i) {
    if (!measured.HasDepth(i)) continue;
    offsets[i] -= time_offset_ms * RightColumnFlow(intrinsics, measured.points[i], velocity);
  }
  return offsets;
}

void Odometry::StartMap(int index, const StereoFeatures& features) {
  // Start (or keep waiting for) the first keyframe at the identity.
  const Pose T_w_c = index == 0 ? Pose::Identity() : trajectory_.T_w_c(index - 1, map_);
  trajectory_.Append(T_w_c, map_);
  if (index > 0) ++lost_frames_;
  if (features.CountWithDepth() >= options_.frontend.motion.min_inliers) {
    AddKeyframe(index, T_w_c, features, {}, false);
  }
}

void Odometry::AddKeyframe(int index, const Pose& T_w_c, const StereoFeatures& features,
                           const std::vector<WindowMap::Track>& tracks, bool anchor) {
  int k = 0;
  if (ba()) {
    map_.SlideWindow();
    k = map_.AddKeyframe(T_w_c, anchor, features, tracks,
                         applied_offsets_.empty() ? nullptr : &applied_offsets_, frame_velocity_);
    if (closes_loops()) {
      loop_keyframes_.push_back(
          MakeLoopKeyframe(index, features, options_.loops.max_features,
                           applied_offsets_.empty() ? nullptr : &applied_offsets_));
    }
    if (refinement_) {
      refinement_->SetDisparityOffset(disparity_offset_.RefinementTerm());
      refinement_->Advance(camera_, &map_);
      stats_.refined = refinement_->stats().blocks > 0;
      stats_.refine = refinement_->stats();
    }
  } else {
    // Frontend only: the map is the newest keyframe's stereo points.
    map_.ClearLandmarks();
    k = map_.AddKeyframe(T_w_c, anchor, features, {});
  }
  trajectory_.MakeNewestKeyframe(k);
  keyframe_policy_.NewReference(index);
}

void Odometry::StartWindowSolve(int index, StageTimes* times) {
  keyframes_since_solve_ = 0;
  LandWindowSolve(times);  // the previous solve lands first: this one starts from its result
  Stopwatch watch;
  std::unique_ptr<WindowSolve> solve = map_.BuildWindowSolve();
  if (!solve) return;
  solve->problem.disparity_offset = disparity_offset_.TermFor(solve->problem);
  solve->build_ms = watch.ElapsedMs();
  // The solve reads and writes only its own data, so it can run on a second thread while the
  // next frames are tracked against the map as it is. It lands before tracking the frame
  // window.apply_after_frames after this one, or when the next solve starts, or at Finish(),
  // whichever comes first.
  window_scheduler_.Start(std::move(solve),
                          static_cast<size_t>(index + options_.window.apply_after_frames));
}

void Odometry::LandWindowSolve(StageTimes* times) {
  double wait_ms = 0.0;
  const std::unique_ptr<WindowSolve> solve = window_scheduler_.Land(&wait_ms);
  if (!solve) return;
  Stopwatch watch;
  ++stats_.window_solves;
  if (solve->summary.usable) {
    stats_.outliers_removed += map_.ApplyWindowSolve(*solve);
    disparity_offset_.Add(solve->problem);
    stats_.disparity_offset = disparity_offset_.Estimate();
  } else {
    ++stats_.failed_solves;
  }
  if (times) {
    // backend: the work of the solve wherever it ran; backend_wait: how long the frame waited.
    times->Add("backend", solve->build_ms + solve->solve_ms + watch.ElapsedMs());
    times->Add("backend_wait", wait_ms);
  }
}

void Odometry::Finish() {
  LandWindowSolve(nullptr);
  if (!refinement_ || map_.num_keyframes() < 2) return;
  refinement_->SetDisparityOffset(disparity_offset_.RefinementTerm());
  // The poses and points the archive's observations were made with, for a second pass.
  WindowMap::Geometry window_state;
  if (refines_loops()) window_state = map_.SaveGeometry();
  refinement_->Finish(camera_, &map_);
  stats_.refined = refinement_->stats().blocks > 0;
  stats_.refine = refinement_->stats();
  if (closes_loops()) CloseRunLoops(window_state);
}

void Odometry::CloseRunLoops(const WindowMap::Geometry& window_state) {
  const int n = map_.num_keyframes();
  std::vector<Pose> T_w_c;
  std::vector<bool> anchors;
  for (int k = 0; k < n; ++k) {
    T_w_c.push_back(map_.keyframe(k).T_w_c);
    anchors.push_back(map_.keyframe(k).anchor);
  }
  LoopClosureResult result =
      CloseLoops(camera_, loop_keyframes_, anchors, options_.frontend.features.scale_factor,
                 options_.loops, options_.seed, &T_w_c);
  if (result.stats.corrected && refines_loops()) {
    // The batch refinement again, from the pose graph's poses, with the loops' matches as
    // landmarks of both keyframes. It starts from the map as the first pass found it.
    map_.RestoreGeometry(window_state);
    BatchRefinerOptions second_options = options_.batch;
    second_options.block_keyframes = options_.loops.refine_block_keyframes;
    BlockRefinement second(second_options, false);
    second.SetDisparityOffset(disparity_offset_.RefinementTerm());
    second.Guide(T_w_c, LoopLandmarks(result.loops, loop_keyframes_,
                                      options_.frontend.features.scale_factor));
    loop_keyframes_ = {};  // not needed any more: the pass needs the memory
    ReturnFreeMemory();
    second.Finish(camera_, &map_);
    stats_.loops_refine = second.stats();
  } else if (result.stats.corrected) {
    for (int k = 0; k < n; ++k) map_.SetKeyframePose(k, T_w_c[static_cast<size_t>(k)]);
  }
  loops_ = std::move(result.loops);
  stats_.loops = result.stats;
  loop_keyframes_ = {};
}

}  // namespace stereovo
