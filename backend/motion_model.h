#pragma once

#include "core/geometry/se3.h"

namespace stereovo {

// Constant-velocity motion model: the next frame moves as the last tracked step did.
class ConstantVelocityModel {
 public:
  // T_c_w predicted for the frame after the one at T_w_prev.
  Pose Predict(const Pose& T_w_prev) const { return velocity_ * T_w_prev.inverse(); }
  // A frame tracked at T_c_w after the one at T_w_prev: its step is the new velocity. Lost
  // frames leave the velocity as it was.
  void Update(const Pose& T_c_w, const Pose& T_w_prev) { velocity_ = T_c_w * T_w_prev; }
  // T_c(k)_c(k-1) of the last tracked step.
  const Pose& step() const { return velocity_; }

 private:
  Pose velocity_ = Pose::Identity();  // T_c(k)_c(k-1) of the last tracked step
};

}  // namespace stereovo
