#include "backend/refinement_archive.h"

#include <algorithm>
#include <unordered_set>

namespace stereovo {

void RefinementArchive::AddObservation(const StereoObservation& observation) {
  observations_.push_back(observation);
}

void RefinementArchive::KeepPoint(int landmark_id, const Eigen::Vector3d& p_w) {
  points_[landmark_id] = p_w;
}

bool RefinementArchive::UpdatePoint(int landmark_id, const Eigen::Vector3d& p_w) {
  auto it = points_.find(landmark_id);
  if (it == points_.end()) return false;
  it->second = p_w;
  return true;
}

const Eigen::Vector3d* RefinementArchive::FindPoint(int landmark_id) const {
  auto it = points_.find(landmark_id);
  return it == points_.end() ? nullptr : &it->second;
}

void RefinementArchive::AppendObservations(int first, int end,
                                           std::vector<StereoObservation>* out) const {
  for (const StereoObservation& o : observations_) {
    if (o.keyframe_id >= first && o.keyframe_id < end) out->push_back(o);
  }
}

void RefinementArchive::DropBefore(int keyframe) {
  observations_.erase(
      std::remove_if(observations_.begin(), observations_.end(),
                     [&](const StereoObservation& o) { return o.keyframe_id < keyframe; }),
      observations_.end());
  std::unordered_set<int> referenced;
  referenced.reserve(observations_.size());
  for (const StereoObservation& o : observations_) referenced.insert(o.landmark_id);
  for (auto it = points_.begin(); it != points_.end();) {
    it = referenced.count(it->first) ? std::next(it) : points_.erase(it);
  }
  observations_.shrink_to_fit();  // gives the dropped observations' blocks back
}

}  // namespace stereovo
