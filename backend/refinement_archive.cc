#include "backend/refinement_archive.h"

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

void RefinementArchive::AppendTo(WindowProblem* problem) const {
  problem->observations.insert(problem->observations.end(), observations_.begin(),
                               observations_.end());
  for (const auto& [id, p_w] : points_) problem->landmarks.push_back({id, p_w, false});
}

}  // namespace stereovo
