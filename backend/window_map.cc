#include "backend/window_map.h"

#include <algorithm>
#include <unordered_set>

namespace stereovo {

namespace {

// The measurement as the camera took it: u_right without the disparity offset correction the
// features carry (`applied_offsets_px`, see CorrectDisparityOffset).
Eigen::Vector3d Measurement(const StereoFeatures& features, size_t i,
                            const std::vector<double>* applied_offsets_px) {
  const cv::KeyPoint& kp = features.left.keypoints[i];
  if (!features.HasDepth(i)) return {kp.pt.x, kp.pt.y, -1.0};
  const double applied = applied_offsets_px ? (*applied_offsets_px)[i] : 0.0;
  return {kp.pt.x, kp.pt.y, features.u_right[i] - applied};
}

StereoObservation ProblemObservation(int landmark_id, const WindowMap::Observation& o) {
  StereoObservation so;
  so.keyframe_id = o.keyframe;
  so.landmark_id = landmark_id;
  so.uvu = o.uvu;
  so.sigma_px = o.sigma_px;
  return so;
}

}  // namespace

WindowMap::WindowMap(const WindowOptions& options, bool keep_archive,
                     std::function<double(int octave)> pixel_sigma)
    : options_(options), keep_archive_(keep_archive), pixel_sigma_(std::move(pixel_sigma)) {}

const WindowMap::Landmark* WindowMap::FindLandmark(int id) const {
  auto it = landmarks_.find(id);
  return it == landmarks_.end() ? nullptr : &it->second;
}

int WindowMap::WindowStart() const {
  return std::max(0, static_cast<int>(keyframes_.size()) - options_.size);
}

// Landmarks seen by a single keyframe are not archived: they cannot constrain any pose (their
// point absorbs the residual).
bool WindowMap::KeepsInArchive(const Landmark& landmark) const {
  return keep_archive_ && landmark.track_length > 1;
}

std::vector<MapPoint> WindowMap::TrackingPoints() const {
  std::vector<MapPoint> points;
  points.reserve(landmarks_.size());
  for (const auto& [id, lm] : landmarks_) {
    MapPoint mp;
    mp.id = id;
    mp.p_w = lm.p_w;
    mp.descriptor = lm.descriptor;
    mp.octave = lm.octave;
    points.push_back(std::move(mp));
  }
  return points;
}

int WindowMap::AddKeyframe(const Pose& T_w_c, bool anchor, const StereoFeatures& features,
                           const std::vector<Track>& tracks,
                           const std::vector<double>* applied_offsets_px,
                           const Eigen::Matrix<double, 6, 1>& point_velocity) {
  const int k = static_cast<int>(keyframes_.size());
  Keyframe kf;
  kf.T_w_c = T_w_c;
  kf.anchor = anchor;
  kf.point_velocity = point_velocity;
  keyframes_.push_back(kf);

  std::vector<bool> used(features.size(), false);
  for (const auto& [id, feature] : tracks) {
    auto it = landmarks_.find(id);
    if (it == landmarks_.end()) continue;
    const size_t f = static_cast<size_t>(feature);
    ++it->second.track_length;
    it->second.observations.push_back({k, Measurement(features, f, applied_offsets_px),
                                       pixel_sigma_(features.left.keypoints[f].octave)});
    it->second.descriptor = features.left.descriptors.row(feature);  // latest appearance
    it->second.octave = features.left.keypoints[f].octave;
    used[f] = true;
  }
  for (size_t i = 0; i < features.size(); ++i) {
    if (used[i] || !features.HasDepth(i)) continue;
    Landmark lm;
    lm.p_w = T_w_c * features.points[i];
    lm.descriptor = features.left.descriptors.row(static_cast<int>(i));
    lm.octave = features.left.keypoints[i].octave;
    lm.observations.push_back(
        {k, Measurement(features, i, applied_offsets_px), pixel_sigma_(lm.octave)});
    landmarks_.emplace(next_landmark_id_++, std::move(lm));
  }
  return k;
}

void WindowMap::SlideWindow() {
  const int start = std::max(0, static_cast<int>(keyframes_.size()) + 1 - options_.size);
  for (auto it = landmarks_.begin(); it != landmarks_.end();) {
    auto& obs = it->second.observations;
    auto keep = std::stable_partition(obs.begin(), obs.end(),
                                      [&](const Observation& o) { return o.keyframe >= start; });
    const bool archived = KeepsInArchive(it->second);
    if (archived) {
      for (auto o = keep; o != obs.end(); ++o) {
        archive_.AddObservation(ProblemObservation(it->first, *o));
      }
    }
    obs.erase(keep, obs.end());
    if (obs.empty()) {
      if (archived) archive_.KeepPoint(it->first, it->second.p_w);
      it = landmarks_.erase(it);
    } else {
      ++it;
    }
  }
}

std::unique_ptr<WindowSolve> WindowMap::BuildWindowSolve() const {
  const int start = WindowStart();
  const int end = static_cast<int>(keyframes_.size());
  if (end - start < 2) return nullptr;
  auto solve = std::make_unique<WindowSolve>();
  solve->start = start;
  solve->first_new_landmark = next_landmark_id_;
  WindowProblem& problem = solve->problem;
  for (int k = start; k < end; ++k) {
    WindowKeyframe wk;
    wk.id = k;
    wk.T_c_w = keyframes_[k].T_w_c.inverse();
    wk.fixed = k < start + options_.fixed_keyframes || keyframes_[k].anchor;
    wk.point_velocity = keyframes_[k].point_velocity;
    problem.keyframes.push_back(wk);
    solve->T_w_c_before.push_back(keyframes_[k].T_w_c);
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
      solve->riders.emplace_back(id, last->keyframe);
      continue;
    }
    for (const Observation& o : lm.observations) {
      if (o.keyframe < start) continue;
      problem.observations.push_back(ProblemObservation(id, o));
    }
    problem.landmarks.push_back({id, lm.p_w, false});
  }
  return solve;
}

int WindowMap::ApplyWindowSolve(const WindowSolve& solve) {
  const WindowProblem& problem = solve.problem;
  const int newest = solve.start + static_cast<int>(problem.keyframes.size()) - 1;
  // What the solve moved, per window keyframe: T_w_c(after) * T_w_c(before)^-1.
  std::vector<Pose> moved;
  for (size_t i = 0; i < problem.keyframes.size(); ++i) {
    moved.push_back(problem.keyframes[i].T_c_w.inverse() * solve.T_w_c_before[i].inverse());
  }
  for (const auto& [id, k] : solve.riders) {
    auto it = landmarks_.find(id);
    if (it != landmarks_.end())
      it->second.p_w = moved[static_cast<size_t>(k - solve.start)] * it->second.p_w;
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
  for (auto it = landmarks_.lower_bound(solve.first_new_landmark); it != landmarks_.end(); ++it) {
    it->second.p_w = follow * it->second.p_w;
  }
  for (const WindowLandmark& wl : problem.landmarks) {
    auto it = landmarks_.find(wl.id);
    if (it != landmarks_.end()) {
      it->second.p_w = wl.p_w;
    } else {
      archive_.UpdatePoint(wl.id, wl.p_w);  // left the window since: refinement starts from it
    }
  }
  // Drop outlier observations still held (an observation is its landmark and keyframe).
  int removed = 0;
  for (const StereoObservation& o : problem.observations) {
    if (!o.outlier) continue;
    auto it = landmarks_.find(o.landmark_id);
    if (it == landmarks_.end()) continue;
    auto& obs = it->second.observations;
    auto hit = std::find_if(obs.begin(), obs.end(),
                            [&](const Observation& x) { return x.keyframe == o.keyframe_id; });
    if (hit == obs.end()) continue;
    obs.erase(hit);
    ++removed;
    if (!obs.empty()) continue;
    // Observations archived before still need the point in the batch refinement.
    if (KeepsInArchive(it->second)) archive_.KeepPoint(it->first, it->second.p_w);
    landmarks_.erase(it);
  }
  return removed;
}

WindowProblem WindowMap::RefinementProblem(int first, int first_free, int end) const {
  WindowProblem problem;
  for (int k = first; k < end; ++k) {
    const Keyframe& kf = keyframes_[static_cast<size_t>(k)];
    problem.keyframes.push_back(
        {k, kf.T_w_c.inverse(), k < first_free || kf.anchor, kf.point_velocity});
  }
  std::vector<StereoObservation> observations;
  archive_.AppendObservations(first, end, &observations);
  if (end > WindowStart()) {
    for (const auto& [id, lm] : landmarks_) {
      for (const Observation& o : lm.observations) {
        if (o.keyframe >= first && o.keyframe < end) {
          observations.push_back(ProblemObservation(id, o));
        }
      }
    }
  }
  // Landmarks that constrain a free pose: two observations or more, one of them by a free
  // keyframe (a single observation only moves its own point).
  struct Count {
    int observations = 0;
    bool free = false;
  };
  std::map<int, Count> counts;  // ordered: the problem's landmark order
  for (const StereoObservation& o : observations) {
    Count& c = counts[o.landmark_id];
    ++c.observations;
    c.free = c.free || (o.keyframe_id >= first_free &&
                        !keyframes_[static_cast<size_t>(o.keyframe_id)].anchor);
  }
  for (const auto& [id, c] : counts) {
    if (c.observations < 2 || !c.free) continue;
    if (const Landmark* lm = FindLandmark(id)) {
      problem.landmarks.push_back({id, lm->p_w, false});
    } else if (const Eigen::Vector3d* p_w = archive_.FindPoint(id)) {
      problem.landmarks.push_back({id, *p_w, false});
    }
  }
  std::unordered_set<int> used;
  used.reserve(problem.landmarks.size());
  for (const WindowLandmark& l : problem.landmarks) used.insert(l.id);
  for (const StereoObservation& o : observations) {
    if (used.count(o.landmark_id)) problem.observations.push_back(o);
  }
  return problem;
}

bool WindowMap::SetLandmarkPoint(int id, const Eigen::Vector3d& p_w) {
  auto it = landmarks_.find(id);
  if (it == landmarks_.end()) return false;
  it->second.p_w = p_w;
  return true;
}

std::vector<int> WindowMap::LandmarkIds() const {
  std::vector<int> ids;
  ids.reserve(landmarks_.size());
  for (const auto& entry : landmarks_) ids.push_back(entry.first);
  return ids;
}

WindowMap::Geometry WindowMap::SaveGeometry() const {
  Geometry geometry;
  for (const Keyframe& kf : keyframes_) geometry.T_w_c.push_back(kf.T_w_c);
  for (const auto& [id, lm] : landmarks_) geometry.points.emplace_back(id, lm.p_w);
  return geometry;
}

void WindowMap::RestoreGeometry(const Geometry& geometry) {
  for (size_t k = 0; k < geometry.T_w_c.size(); ++k) keyframes_[k].T_w_c = geometry.T_w_c[k];
  for (const auto& [id, p_w] : geometry.points) SetLandmarkPoint(id, p_w);
}

}  // namespace stereovo
