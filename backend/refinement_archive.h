#pragma once

#include <deque>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "backend/window_problem.h"

namespace stereovo {

// What left the sliding window, kept for the batch refinement: the observations of keyframes
// that left it and the last points of landmarks that left it. The block refinement drops what
// no later block needs (DropBefore), so that it holds a bounded stretch of the run.
class RefinementArchive {
 public:
  void AddObservation(const StereoObservation& observation);
  // Keeps the point of a landmark that left the window (replacing one kept before).
  void KeepPoint(int landmark_id, const Eigen::Vector3d& p_w);
  // Replaces the point of a landmark kept before; false (and nothing kept) when there is none.
  bool UpdatePoint(int landmark_id, const Eigen::Vector3d& p_w);
  // The kept point of a landmark, or nullptr.
  const Eigen::Vector3d* FindPoint(int landmark_id) const;
  // Appends the observations by keyframes in [first, end), in the order they were added.
  void AppendObservations(int first, int end, std::vector<StereoObservation>* out) const;
  // Drops the observations by keyframes before `keyframe` and the points no kept observation
  // refers to any more.
  void DropBefore(int keyframe);

  size_t num_observations() const { return observations_.size(); }
  size_t num_points() const { return points_.size(); }

 private:
  // In the order added. A deque: it grows without copying itself, so a run that keeps its whole
  // archive (a second refinement pass) holds it once, not up to three times while it grows.
  std::deque<StereoObservation> observations_;
  std::map<int, Eigen::Vector3d> points_;  // by landmark id
};

}  // namespace stereovo
