#include "backend/motion_model.h"

#include <gtest/gtest.h>

namespace stereovo {
namespace {

TEST(ConstantVelocityModel, PredictsTheLastTrackedStepAgain) {
  ConstantVelocityModel motion;
  Pose T_w_prev = Pose::Identity();
  EXPECT_TRUE(motion.Predict(T_w_prev).isApprox(Pose::Identity()));  // at rest until tracked
  Vector6d xi;
  xi << 0.1, 0.0, 1.0, 0.0, 0.02, 0.0;
  const Pose step = ExpSE3(xi);  // T_w_c(k) = T_w_c(k-1) * step
  const Pose T_w_c = T_w_prev * step;
  motion.Update(T_w_c.inverse(), T_w_prev);
  const Pose predicted_T_w_c = motion.Predict(T_w_c).inverse();
  EXPECT_TRUE(predicted_T_w_c.isApprox(T_w_c * step, 1e-12));
}

}  // namespace
}  // namespace stereovo
