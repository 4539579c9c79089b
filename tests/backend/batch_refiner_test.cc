#include "backend/batch_refiner.h"

#include <algorithm>
#include <cstdio>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

double MeanPositionError(const WindowProblem& estimate, const WindowProblem& truth) {
  double sum = 0.0;
  for (size_t i = 0; i < estimate.keyframes.size(); ++i) {
    sum += test::PositionError(estimate.keyframes[i].T_c_w, truth.keyframes[i].T_c_w);
  }
  return sum / std::max<size_t>(estimate.keyframes.size(), 1);
}

double MeanRotationErrorDeg(const WindowProblem& estimate, const WindowProblem& truth) {
  double sum = 0.0;
  for (size_t i = 0; i < estimate.keyframes.size(); ++i) {
    sum += test::RotationErrorDeg(estimate.keyframes[i].T_c_w, truth.keyframes[i].T_c_w);
  }
  return sum / std::max<size_t>(estimate.keyframes.size(), 1);
}

TEST(BatchRefiner, ReducesTheErrorOfAThirtyKeyframeRun) {
  test::SceneSpec spec;
  spec.keyframes = 30;
  spec.landmarks = 1500;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem problem = scene.initial;
  // Only the first keyframe may be fixed in a batch: the refiner fixes it itself.
  problem.keyframes[0].fixed = false;
  const double position_before = MeanPositionError(problem, scene.truth);
  const double rotation_before = MeanRotationErrorDeg(problem, scene.truth);

  const BatchRefiner refiner{BatchRefinerOptions()};
  const BatchRefineSummary summary = refiner.Refine(scene.camera, &problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  const double position_after = MeanPositionError(problem, scene.truth);
  const double rotation_after = MeanRotationErrorDeg(problem, scene.truth);
  std::printf(
      "batch: %d keyframes, %d landmarks, %d observations used, cost %.1f -> %.1f, "
      "%d iterations, %.1f ms; mean position %.4f -> %.4f m, rotation %.3f -> %.4f deg\n",
      summary.num_keyframes, summary.num_landmarks, summary.num_observations_used,
      summary.initial_cost, summary.final_cost, summary.iterations, summary.solve_time_s * 1e3,
      position_before, position_after, rotation_before, rotation_after);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_EQ(summary.num_fixed_keyframes, 1);
  EXPECT_LT(position_after, 0.25 * position_before);
  EXPECT_LT(rotation_after, 0.1 * rotation_before);
  EXPECT_TRUE(problem.keyframes[0].T_c_w.isApprox(scene.initial.keyframes[0].T_c_w, 0.0));
}

// The key each field is bound to is checked in odometry_config_test.cc.
TEST(BatchRefinerOptions, ValidateNamesTheField) {
  BatchRefinerOptions options;
  options.bundle.max_iterations = 0;
  EXPECT_THROW(BatchRefiner{options}, OptionError);
  try {
    options.Validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.bundle.max_iterations);
    EXPECT_STREQ(e.what(), "must be at least 1");
  }
}

}  // namespace
}  // namespace stereovo
