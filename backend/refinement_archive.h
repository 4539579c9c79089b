#pragma once

#include <cstdint>
#include <deque>
#include <vector>

#include <Eigen/Core>

#include "backend/window_problem.h"

namespace stereovo {

// What left the sliding window, kept for the batch refinement: the observations of keyframes
// that left it and the last points of landmarks that left it. The block refinement drops what
// no later block needs (DropBefore), so that it holds a bounded stretch of the run.
//
// Observations are kept in 24 bytes (a StereoObservation takes 48) and come back exactly as
// added: u_left and v must be floats (keypoint coordinates are), u_right is kept whole, sigma_px
// is one of at most 256 values (one per pyramid octave) and the outlier flag must be unset
// (what leaves the window carries none). A run that keeps its whole archive for a second pass
// (loops.refine) holds millions of them.
class RefinementArchive {
 public:
  // Throws std::invalid_argument for an observation it cannot keep exactly (see above) and
  // std::length_error beyond 2^24 keyframes.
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
  size_t num_points() const { return num_points_; }

 private:
  struct Kept {
    uint32_t keyframe_and_sigma;  // keyframe id << 8 | index into sigmas_
    int32_t landmark_id;
    float u_left;
    float v;
    double u_right;
    int keyframe() const { return static_cast<int>(keyframe_and_sigma >> 8); }
  };
  static_assert(sizeof(Kept) == 24, "an archived observation takes 24 bytes");

  static constexpr size_t kNone = static_cast<size_t>(-1);
  uint32_t SigmaIndex(double sigma_px);
  // The slot of a landmark's kept point, or kNone.
  size_t KeptSlot(int landmark_id) const;

  // In the order added. A deque: it grows without copying itself, so a run that keeps its whole
  // archive (a second refinement pass) holds it once, not up to three times while it grows.
  std::deque<Kept> observations_;
  std::vector<double> sigmas_;  // the distinct sigma_px values, in order of first use
  // The kept points by landmark id, from first_point_id_ on, and whether each id has one.
  // Landmark ids are dense and about half of them are kept (1.04 M of 2.1 M on the 4541-frame
  // street replay), so 25 bytes an id cost about 50 a point, where a std::map took 80.
  std::deque<Eigen::Vector3d> points_;
  std::deque<bool> kept_;
  int first_point_id_ = 0;
  size_t num_points_ = 0;
};

}  // namespace stereovo
