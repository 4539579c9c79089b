#include "backend/refinement_archive.h"

#include <algorithm>
#include <stdexcept>
#include <string>

namespace stereovo {

namespace {

constexpr uint32_t kMaxKeyframes = 1u << 24;

bool IsFloat(double x) { return static_cast<double>(static_cast<float>(x)) == x; }

}  // namespace

uint32_t RefinementArchive::SigmaIndex(double sigma_px) {
  for (size_t i = 0; i < sigmas_.size(); ++i) {
    if (sigmas_[i] == sigma_px) return static_cast<uint32_t>(i);
  }
  if (sigmas_.size() == 256) {
    throw std::invalid_argument("refinement archive: more than 256 distinct pixel sigmas");
  }
  sigmas_.push_back(sigma_px);
  return static_cast<uint32_t>(sigmas_.size() - 1);
}

void RefinementArchive::AddObservation(const StereoObservation& observation) {
  if (observation.outlier || !IsFloat(observation.uvu.x()) || !IsFloat(observation.uvu.y())) {
    throw std::invalid_argument(
        "refinement archive: observations must have float pixel coordinates and no outlier flag");
  }
  if (observation.keyframe_id < 0 ||
      static_cast<uint32_t>(observation.keyframe_id) >= kMaxKeyframes) {
    throw std::length_error("refinement archive: keyframe id " +
                            std::to_string(observation.keyframe_id) + " out of range");
  }
  Kept kept;
  kept.keyframe_and_sigma =
      static_cast<uint32_t>(observation.keyframe_id) << 8 | SigmaIndex(observation.sigma_px);
  kept.landmark_id = observation.landmark_id;
  kept.u_left = static_cast<float>(observation.uvu.x());
  kept.v = static_cast<float>(observation.uvu.y());
  kept.u_right = observation.uvu.z();
  observations_.push_back(kept);
}

void RefinementArchive::KeepPoint(int landmark_id, const Eigen::Vector3d& p_w) {
  if (points_.empty()) first_point_id_ = landmark_id;
  for (; landmark_id < first_point_id_; --first_point_id_) {
    points_.emplace_front(Eigen::Vector3d::Zero());
    kept_.push_front(false);
  }
  while (landmark_id - first_point_id_ >= static_cast<int>(points_.size())) {
    points_.emplace_back(Eigen::Vector3d::Zero());
    kept_.push_back(false);
  }
  const size_t slot = static_cast<size_t>(landmark_id - first_point_id_);
  if (!kept_[slot]) ++num_points_;
  kept_[slot] = true;
  points_[slot] = p_w;
}

bool RefinementArchive::UpdatePoint(int landmark_id, const Eigen::Vector3d& p_w) {
  const size_t slot = KeptSlot(landmark_id);
  if (slot == kNone) return false;
  points_[slot] = p_w;
  return true;
}

const Eigen::Vector3d* RefinementArchive::FindPoint(int landmark_id) const {
  const size_t slot = KeptSlot(landmark_id);
  return slot == kNone ? nullptr : &points_[slot];
}

size_t RefinementArchive::KeptSlot(int landmark_id) const {
  if (landmark_id < first_point_id_) return kNone;
  const size_t slot = static_cast<size_t>(landmark_id - first_point_id_);
  return slot < points_.size() && kept_[slot] ? slot : kNone;
}

void RefinementArchive::AppendObservations(int first, int end,
                                           std::vector<StereoObservation>* out) const {
  for (const Kept& k : observations_) {
    const int keyframe = k.keyframe();
    if (keyframe < first || keyframe >= end) continue;
    StereoObservation o;
    o.keyframe_id = keyframe;
    o.landmark_id = k.landmark_id;
    o.uvu = Eigen::Vector3d(k.u_left, k.v, k.u_right);
    o.sigma_px = sigmas_[k.keyframe_and_sigma & 0xffu];
    out->push_back(o);
  }
}

void RefinementArchive::DropBefore(int keyframe) {
  observations_.erase(std::remove_if(observations_.begin(), observations_.end(),
                                     [&](const Kept& k) { return k.keyframe() < keyframe; }),
                      observations_.end());
  std::vector<bool> referenced(points_.size(), false);
  for (const Kept& k : observations_) {
    const size_t slot = static_cast<size_t>(k.landmark_id - first_point_id_);
    if (k.landmark_id >= first_point_id_ && slot < referenced.size()) referenced[slot] = true;
  }
  for (size_t slot = 0; slot < kept_.size(); ++slot) {
    if (kept_[slot] && !referenced[slot]) {
      kept_[slot] = false;
      --num_points_;
    }
  }
  while (!kept_.empty() && !kept_.front()) {
    kept_.pop_front();
    points_.pop_front();
    ++first_point_id_;
  }
  while (!kept_.empty() && !kept_.back()) {
    kept_.pop_back();
    points_.pop_back();
  }
  // Gives the dropped blocks back.
  observations_.shrink_to_fit();
  points_.shrink_to_fit();
  kept_.shrink_to_fit();
}

}  // namespace stereovo
