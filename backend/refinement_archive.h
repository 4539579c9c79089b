#pragma once

#include <map>
#include <vector>

#include <Eigen/Core>

#include "backend/window_problem.h"

namespace stereovo {

// What left the sliding window, kept for the batch refinement over the whole run: the
// observations of keyframes that left it and the last points of landmarks that left it.
class RefinementArchive {
 public:
  void AddObservation(const StereoObservation& observation);
  // Keeps the point of a landmark that left the window (replacing one kept before).
  void KeepPoint(int landmark_id, const Eigen::Vector3d& p_w);
  // Replaces the point of a landmark kept before; false (and nothing kept) when there is none.
  bool UpdatePoint(int landmark_id, const Eigen::Vector3d& p_w);
  // Appends the observations (in the order they were added) and the points (by landmark id)
  // to `problem`.
  void AppendTo(WindowProblem* problem) const;

  size_t num_observations() const { return observations_.size(); }
  size_t num_points() const { return points_.size(); }

 private:
  std::vector<StereoObservation> observations_;
  std::map<int, Eigen::Vector3d> points_;  // ordered: the problem's landmark order
};

}  // namespace stereovo
