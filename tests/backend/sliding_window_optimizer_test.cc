#include "backend/sliding_window_optimizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <random>
#include <thread>
#include <unordered_map>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "core/geometry/disparity_field.h"
#include "core/util/error.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

struct WindowErrors {
  double max_position_m = 0.0;
  double max_rotation_deg = 0.0;
  double outlier_recall = 0.0;    // planted outliers flagged / planted outliers
  double inlier_flag_rate = 0.0;  // clean observations flagged / clean observations
  double median_landmark_error_m = 0.0;
};

WindowErrors Measure(const test::Scene& scene, const WindowProblem& result) {
  WindowErrors e;
  for (size_t i = 0; i < result.keyframes.size(); ++i) {
    e.max_position_m =
        std::max(e.max_position_m,
                 test::PositionError(result.keyframes[i].T_c_w, scene.truth.keyframes[i].T_c_w));
    e.max_rotation_deg =
        std::max(e.max_rotation_deg,
                 test::RotationErrorDeg(result.keyframes[i].T_c_w, scene.truth.keyframes[i].T_c_w));
  }
  int gross = 0, gross_flagged = 0, clean = 0, clean_flagged = 0;
  for (size_t i = 0; i < scene.gross.size(); ++i) {
    const bool flagged = result.observations[i].outlier;
    if (scene.gross[i]) {
      ++gross;
      gross_flagged += flagged ? 1 : 0;
    } else {
      ++clean;
      clean_flagged += flagged ? 1 : 0;
    }
  }
  e.outlier_recall = gross > 0 ? static_cast<double>(gross_flagged) / gross : 1.0;
  e.inlier_flag_rate = static_cast<double>(clean_flagged) / std::max(clean, 1);
  std::vector<double> errors;
  for (size_t i = 0; i < scene.truth.landmarks.size(); ++i) {
    errors.push_back((result.landmarks[i].p_w - scene.truth.landmarks[i].p_w).norm());
  }
  if (!errors.empty()) {
    std::nth_element(errors.begin(), errors.begin() + errors.size() / 2, errors.end());
    e.median_landmark_error_m = errors[errors.size() / 2];
  }
  return e;
}

// The largest keyframe position error of a solved window against the scene's truth, m.
double WorstPositionError(const test::Scene& scene, const WindowProblem& p) {
  double worst = 0.0;
  for (size_t i = 0; i < p.keyframes.size(); ++i) {
    worst =
        std::max(worst, test::PositionError(p.keyframes[i].T_c_w, scene.truth.keyframes[i].T_c_w));
  }
  return worst;
}

WindowOptimizerOptions DeterministicOptions() {
  WindowOptimizerOptions options;
  options.max_solver_time_s = 0.0;  // iteration-bounded only: reproducible on a loaded machine
  return options;
}

// The settings these tests solve with directly: what BundleSettings held by default before the
// options were shared (10 iterations, 5 after culling, landmarks up to 200 m, no time budget).
BundleOptions DirectBundleOptions() {
  return BundleOptions(/*max_iterations=*/10, /*refine_iterations_after_culling=*/5,
                       /*max_landmark_depth=*/200.0);
}

// Thresholds measured on this scene (seed 42): reprojection only reaches 0.003 m / 0.018 deg
// with 0.04 % of clean observations flagged; with the alignment term at weight 0.3, 0.005 m and
// 1.1 % (other seeds: up to 0.008 m, and 0.011 m / 1.5 % with alignment). Observations have sigma
// = 1.2^octave px and noise 0.5 * 1.2^octave px, as a frontend with 1 px nominal sigma and
// sub-pixel keypoints would produce; with sigma equal to the noise, the 95 % gate would by
// construction flag ~5 % of clean observations.
void ExpectAccurateWindow(const WindowOptimizerOptions& options, double max_position_m,
                          double max_inlier_flag_rate) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  WindowProblem problem = scene.initial;
  const WindowErrors before = Measure(scene, problem);
  const WindowSolveSummary summary = Optimize(scene.camera, options, &problem);
  const WindowErrors after = Measure(scene, problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  std::printf(
      "window: %zu obs, cost %.1f -> %.1f, %d iterations in %d solves, %.1f ms; position %.4f -> "
      "%.4f m, rotation %.3f -> %.4f deg, landmarks %.3f -> %.3f m, recall %.3f, inliers "
      "flagged %.4f\n",
      problem.observations.size(), summary.initial_cost, summary.final_cost, summary.iterations,
      summary.num_solves, summary.solve_time_s * 1e3, before.max_position_m, after.max_position_m,
      before.max_rotation_deg, after.max_rotation_deg, before.median_landmark_error_m,
      after.median_landmark_error_m, after.outlier_recall, after.inlier_flag_rate);
  EXPECT_LT(summary.final_cost, summary.initial_cost);
  EXPECT_LT(after.max_position_m, max_position_m);
  EXPECT_LT(after.max_rotation_deg, 0.05);
  EXPECT_GT(after.outlier_recall, 0.95);
  EXPECT_LT(after.inlier_flag_rate, max_inlier_flag_rate);
  EXPECT_LT(after.median_landmark_error_m, 0.5 * before.median_landmark_error_m);
  // The gauge keyframe is untouched.
  EXPECT_TRUE(problem.keyframes[0].T_c_w.isApprox(scene.truth.keyframes[0].T_c_w, 0.0));
}

TEST(SlidingWindowOptimizer, RecoversPosesAndFlagsOutliers) {
  WindowOptimizerOptions options = DeterministicOptions();
  options.bundle.use_alignment_residual = false;
  ExpectAccurateWindow(options, 0.015, 0.005);
}

TEST(SlidingWindowOptimizer, RecoversPosesWithAlignmentResidual) {
  WindowOptimizerOptions options = DeterministicOptions();
  options.bundle.use_alignment_residual = true;
  options.bundle.alignment_weight = 0.3;
  ExpectAccurateWindow(options, 0.02, 0.02);
}

TEST(SlidingWindowOptimizer, SparseAndDenseSchurAgree) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  BundleSolveSettings dense, sparse;
  dense.linear_solver = SchurSolver::kDenseSchur;
  sparse.linear_solver = SchurSolver::kSparseSchur;
  WindowProblem a = scene.initial, b = scene.initial;
  ASSERT_TRUE(SolveBundle(scene.camera, DirectBundleOptions(), dense, &a).usable);
  ASSERT_TRUE(SolveBundle(scene.camera, DirectBundleOptions(), sparse, &b).usable);
  for (size_t i = 0; i < a.keyframes.size(); ++i) {
    EXPECT_LT(test::PositionError(a.keyframes[i].T_c_w, b.keyframes[i].T_c_w), 1e-6);
  }
  EXPECT_EQ(a.NumOutliers(), b.NumOutliers());
}

TEST(SlidingWindowOptimizer, IsBitReproducible) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  WindowProblem a = scene.initial, b = scene.initial;
  Optimize(scene.camera, DeterministicOptions(), &a);
  Optimize(scene.camera, DeterministicOptions(), &b);
  for (size_t i = 0; i < a.keyframes.size(); ++i) {
    EXPECT_EQ(a.keyframes[i].T_c_w.matrix(), b.keyframes[i].T_c_w.matrix());
  }
  for (size_t i = 0; i < a.landmarks.size(); ++i) EXPECT_EQ(a.landmarks[i].p_w, b.landmarks[i].p_w);
}

TEST(SlidingWindowOptimizer, SurvivesNaNAndPointsBehindTheCamera) {
  test::SceneSpec spec;
  spec.landmarks = 150;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem problem = scene.initial;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  problem.landmarks[3].p_w.x() = nan;
  problem.keyframes[5].T_c_w.translation().y() = nan;
  problem.observations[10].uvu.y() = nan;
  problem.observations[11].sigma_px = 0.0;
  problem.landmarks[7].p_w = problem.keyframes[2].T_c_w.inverse() * Eigen::Vector3d(0, 0, -5);
  problem.observations.push_back({2, 7, Eigen::Vector3d(600, 180, 590), 1.0, false});
  problem.observations.push_back({99, 7, Eigen::Vector3d(600, 180, 590), 1.0, false});  // no kf

  const WindowSolveSummary summary = Optimize(scene.camera, DeterministicOptions(), &problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_TRUE(std::isfinite(summary.initial_cost));
  EXPECT_TRUE(std::isfinite(summary.final_cost));
  EXPECT_GE(summary.num_rejected_input, 4);
  for (size_t i = 0; i < problem.keyframes.size(); ++i) {
    if (i != 5) {
      EXPECT_TRUE(problem.keyframes[i].T_c_w.matrix().allFinite()) << i;
    }
  }
  for (size_t i = 0; i < problem.landmarks.size(); ++i) {
    if (i != 3) {
      EXPECT_TRUE(problem.landmarks[i].p_w.allFinite()) << i;
    }
  }
  EXPECT_TRUE(problem.observations[10].outlier);
  EXPECT_TRUE(problem.observations[11].outlier);
  EXPECT_TRUE(problem.observations[problem.observations.size() - 2].outlier);
  EXPECT_TRUE(problem.observations.back().outlier);
  for (const StereoObservation& o : problem.observations) {
    if (o.landmark_id == 3 || o.keyframe_id == 5) {
      EXPECT_TRUE(o.outlier);
    }
  }
}

TEST(SlidingWindowOptimizer, HandlesFixedLandmarksAndMonocularObservations) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  WindowProblem problem = scene.initial;
  // Every 10th landmark fixed at its true position; every 4th observation monocular.
  for (size_t i = 0; i < problem.landmarks.size(); i += 10) {
    problem.landmarks[i].p_w = scene.truth.landmarks[i].p_w;
    problem.landmarks[i].fixed = true;
  }
  for (size_t i = 0; i < problem.observations.size(); i += 4) problem.observations[i].uvu.z() = -1;
  // A landmark with a single monocular observation: depth unobservable, must be held constant.
  const Eigen::Vector3d lonely = problem.keyframes[4].T_c_w.inverse() * Eigen::Vector3d(1, 0, 20);
  problem.landmarks.push_back({1000, lonely, false});
  problem.observations.push_back(
      {4, 1000, scene.camera.ProjectStereo(Eigen::Vector3d(1, 0, 20)), 1.0, false});
  problem.observations.back().uvu.z() = -1.0;

  const WindowSolveSummary summary = Optimize(scene.camera, DeterministicOptions(), &problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  const WindowErrors after = Measure(scene, problem);
  EXPECT_LT(after.max_position_m, 0.015);
  EXPECT_LT(after.max_rotation_deg, 0.05);
  EXPECT_GT(after.outlier_recall, 0.9);
  for (size_t i = 0; i < scene.truth.landmarks.size(); i += 10) {
    EXPECT_EQ(problem.landmarks[i].p_w, scene.truth.landmarks[i].p_w);
  }
  EXPECT_EQ(problem.landmarks.back().p_w, lonely);
}

TEST(SlidingWindowOptimizer, ReportsTheTimeBudget) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  WindowProblem problem = scene.initial;
  WindowOptimizerOptions options;
  options.max_solver_time_s = 1e-9;
  const WindowSolveSummary summary = Optimize(scene.camera, options, &problem);
  ASSERT_TRUE(summary.usable) << summary.message;
  EXPECT_TRUE(summary.hit_time_limit);
  EXPECT_EQ(summary.num_new_outliers, 0);  // no culling from an unconverged state
  EXPECT_LE(summary.final_cost, summary.initial_cost);
  for (const WindowKeyframe& kf : problem.keyframes) EXPECT_TRUE(kf.T_c_w.matrix().allFinite());
}

TEST(SlidingWindowOptimizer, EmptyProblemIsHarmless) {
  WindowProblem problem;
  const WindowSolveSummary summary = Optimize(test::TestCamera(), DeterministicOptions(), &problem);
  EXPECT_TRUE(summary.usable);
  EXPECT_EQ(summary.num_observations_used, 0);
}

TEST(SlidingWindowOptimizer, FixesTheFirstKeyframeWhenNoneIsFixed) {
  const test::Scene scene = test::MakeScene(test::SceneSpec{});
  WindowProblem problem = scene.initial;
  problem.keyframes[0].fixed = false;
  const WindowSolveSummary summary = Optimize(scene.camera, DeterministicOptions(), &problem);
  ASSERT_TRUE(summary.usable);
  EXPECT_EQ(summary.num_fixed_keyframes, 1);
  EXPECT_TRUE(problem.keyframes[0].T_c_w.isApprox(scene.initial.keyframes[0].T_c_w, 0.0));
}

// Every measured u_right 1.3 px too large (disparities 1.3 px too small, as with a right
// principal point stated 1.3 px too small): the window estimates the offset under its prior
// and recovers the poses; with the offset ignored they come out off.
TEST(SlidingWindowOptimizer, EstimatesADisparityOffset) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem shifted = scene.initial;
  for (StereoObservation& o : shifted.observations) {
    if (o.IsStereo()) o.uvu.z() += 1.3;
  }
  const auto worst_error = [&](const WindowProblem& p) { return WorstPositionError(scene, p); };
  WindowProblem ignored = shifted;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &ignored).usable);
  WindowProblem estimated = shifted;
  estimated.disparity_offset.estimate = true;
  estimated.disparity_offset.prior_sigma_px = 2.0;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &estimated).usable);
  EXPECT_NEAR(estimated.disparity_offset.value, -1.3, 0.1);
  EXPECT_LT(worst_error(estimated), 0.5 * worst_error(ignored));
  // Known and held constant, the offset gives the same correction.
  WindowProblem known = shifted;
  known.disparity_offset.value = -1.3;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &known).usable);
  EXPECT_EQ(known.disparity_offset.value, -1.3);
  EXPECT_LT(worst_error(known), 0.5 * worst_error(ignored));
}

// The profile: with the upper half's landmarks' disparities 0.6 px further off than the lower
// half's, two row bands read offsets 0.6 px apart and two column bands (each half upper, half
// lower) read the same; the window's own solution is the one without the profile, bit for bit.
TEST(SlidingWindowOptimizer, MeasuresTheOffsetProfileWithoutChangingTheSolution) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem shifted = scene.initial;
  const auto keyframe = shifted.KeyframeIndex();
  // A landmark's band: the row of its stereo observation in its earliest keyframe.
  std::unordered_map<int, std::pair<int, double>> first_row;  // landmark -> (keyframe, row)
  for (const StereoObservation& o : shifted.observations) {
    if (!o.IsStereo()) continue;
    const int k = keyframe.at(o.keyframe_id);
    const auto it = first_row.find(o.landmark_id);
    if (it == first_row.end() || k < it->second.first) first_row[o.landmark_id] = {k, o.uvu.y()};
  }
  int upper = 0, lower = 0;
  for (StereoObservation& o : shifted.observations) {
    if (!o.IsStereo()) continue;
    const bool top = first_row.at(o.landmark_id).second < 0.5 * scene.camera.height;
    o.uvu.z() += top ? 1.9 : 1.3;
    (top ? upper : lower) += 1;
  }
  ASSERT_GT(upper, 200);
  ASSERT_GT(lower, 200);
  WindowProblem plain = shifted;
  plain.disparity_offset.estimate = true;
  WindowProblem profiled = plain;
  profiled.disparity_offset.profile_rows = 2;
  profiled.disparity_offset.profile_columns = 2;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &plain).usable);
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &profiled).usable);
  const DisparityOffsetTerm& term = profiled.disparity_offset;
  EXPECT_EQ(term.value, plain.disparity_offset.value);
  for (size_t i = 0; i < plain.keyframes.size(); ++i) {
    EXPECT_TRUE(profiled.keyframes[i].T_c_w.isApprox(plain.keyframes[i].T_c_w, 0.0)) << i;
  }
  for (size_t i = 0; i < plain.landmarks.size(); ++i) {
    EXPECT_EQ(profiled.landmarks[i].p_w, plain.landmarks[i].p_w) << i;
  }
  ASSERT_EQ(term.row_profile.size(), 2u);
  ASSERT_EQ(term.column_profile.size(), 2u);
  std::printf("offset %+.3f; rows %+.3f %+.3f; columns %+.3f %+.3f\n", term.value,
              term.row_profile[0], term.row_profile[1], term.column_profile[0],
              term.column_profile[1]);
  EXPECT_NEAR(term.row_profile[0], -1.9, 0.1);
  EXPECT_NEAR(term.row_profile[1], -1.3, 0.1);
  EXPECT_NEAR(term.row_profile[0] - term.row_profile[1], -0.6, 0.1);
  EXPECT_NEAR(term.column_profile[0], term.column_profile[1], 0.1);
  EXPECT_LT(term.value, -1.3);
  EXPECT_GT(term.value, -1.9);
  // Bit-reproducible: solved again on another thread, the same profile. (The bands' blocks live in
  // the poses' vector, so Ceres orders them the same in every run; in a vector of their own they
  // varied between calib-check runs in the last digits, which this window does not show.)
  WindowProblem again = shifted;
  again.disparity_offset = profiled.disparity_offset;
  again.disparity_offset.value = 0.0;
  again.disparity_offset.row_profile.clear();
  again.disparity_offset.column_profile.clear();
  std::thread([&] { Optimize(scene.camera, DeterministicOptions(), &again); }).join();
  EXPECT_EQ(again.disparity_offset.row_profile, term.row_profile);
  EXPECT_EQ(again.disparity_offset.column_profile, term.column_profile);
  // Without the image size there are no bands to read.
  StereoCamera sizeless = scene.camera;
  sizeless.width = 0;
  sizeless.height = 0;
  WindowProblem unsized = plain;
  unsized.disparity_offset = profiled.disparity_offset;
  ASSERT_TRUE(Optimize(sizeless, DeterministicOptions(), &unsized).usable);
  ASSERT_EQ(unsized.disparity_offset.row_profile.size(), 2u);
  EXPECT_TRUE(std::isnan(unsized.disparity_offset.row_profile[0]));
  EXPECT_TRUE(std::isnan(unsized.disparity_offset.row_profile[1]));
  // Without the offset estimated there is no profile.
  WindowProblem held = shifted;
  held.disparity_offset.profile_rows = 2;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &held).usable);
  EXPECT_TRUE(held.disparity_offset.row_profile.empty());
}

// A static disparity field: u_right off by 1.3 px plus a saddle (1.0 px y^2 - 0.8 px x^2, x and y
// over the half image). Estimated jointly with the offset, the window recovers both coefficients
// and the offset, and places the keyframes closer than the offset alone (on this seed 0.004 m
// against 0.013 m; the truth-corrected solve's is 0.011, so part of that is luck of the noise);
// known and held, the field corrects the measurements exactly; with the profile measured, the
// bands read what the field leaves (flat).
TEST(SlidingWindowOptimizer, EstimatesADisparityField) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  const test::Scene scene = test::MakeScene(spec);
  constexpr double kRows = 1.0, kColumns = 0.8;
  WindowProblem shifted = scene.initial;
  for (StereoObservation& o : shifted.observations) {
    if (!o.IsStereo()) continue;
    o.uvu.z() += 1.3 - DisparityFieldAt(scene.camera, kRows, kColumns, o.uvu.x(), o.uvu.y());
  }
  const auto worst_error = [&](const WindowProblem& p) { return WorstPositionError(scene, p); };
  WindowProblem offset_only = shifted;
  offset_only.disparity_offset.estimate = true;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &offset_only).usable);
  EXPECT_EQ(offset_only.disparity_offset.field_rows_px, 0.0);
  WindowProblem field = shifted;
  field.disparity_offset.estimate = true;
  field.disparity_offset.estimate_field = true;
  field.disparity_offset.field_prior_sigma_px = 2.0;
  field.disparity_offset.profile_rows = 4;
  field.disparity_offset.profile_columns = 4;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &field).usable);
  const DisparityOffsetTerm& term = field.disparity_offset;
  std::printf("offset %+.3f, field %+.3f y^2 %+.3f -x^2; worst position %.4f m, offset only %.4f\n",
              term.value, term.field_rows_px, term.field_columns_px, worst_error(field),
              worst_error(offset_only));
  EXPECT_NEAR(term.value, -1.3, 0.1);
  EXPECT_NEAR(term.field_rows_px, kRows, 0.15);
  EXPECT_NEAR(term.field_columns_px, kColumns, 0.15);
  EXPECT_LT(worst_error(field), worst_error(offset_only));
  double lo = 1e9, hi = -1e9;
  for (const std::vector<double>* profile : {&term.row_profile, &term.column_profile}) {
    ASSERT_EQ(profile->size(), 4u);
    for (double band : *profile) {
      if (!std::isfinite(band)) continue;
      lo = std::min(lo, band);
      hi = std::max(hi, band);
    }
  }
  EXPECT_LT(hi - lo, 0.2);
  // Known and held constant, the field corrects the measurements exactly: the solve is that of
  // the observations without the shift, to rounding; the held field is not written over.
  WindowProblem clean = scene.initial;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &clean).usable);
  WindowProblem known = shifted;
  known.disparity_offset.value = -1.3;
  known.disparity_offset.field_rows_px = kRows;
  known.disparity_offset.field_columns_px = kColumns;
  ASSERT_TRUE(Optimize(scene.camera, DeterministicOptions(), &known).usable);
  EXPECT_EQ(known.disparity_offset.field_rows_px, kRows);
  for (size_t i = 0; i < known.keyframes.size(); ++i) {
    EXPECT_LT(test::PositionError(known.keyframes[i].T_c_w, clean.keyframes[i].T_c_w), 1e-6) << i;
  }
  // Without the image size the field is zero: nothing to estimate, the offset alone.
  StereoCamera sizeless = scene.camera;
  sizeless.width = 0;
  sizeless.height = 0;
  WindowProblem unsized = shifted;
  unsized.disparity_offset = field.disparity_offset;
  unsized.disparity_offset.value = 0.0;
  unsized.disparity_offset.field_rows_px = 0.0;
  unsized.disparity_offset.field_columns_px = 0.0;
  ASSERT_TRUE(Optimize(sizeless, DeterministicOptions(), &unsized).usable);
  EXPECT_NEAR(unsized.disparity_offset.field_rows_px, 0.0, 1e-9);
  // Reproducible on another thread.
  WindowProblem again = shifted;
  again.disparity_offset = field.disparity_offset;
  again.disparity_offset.value = 0.0;
  again.disparity_offset.field_rows_px = 0.0;
  again.disparity_offset.field_columns_px = 0.0;
  std::thread([&] { Optimize(scene.camera, DeterministicOptions(), &again); }).join();
  EXPECT_EQ(again.disparity_offset.field_rows_px, term.field_rows_px);
  EXPECT_EQ(again.disparity_offset.field_columns_px, term.field_columns_px);
  EXPECT_EQ(again.disparity_offset.row_profile, term.row_profile);
}

// A far-field window (10-150 m) whose observations carry the errors the sparse matcher makes: a
// keypoint error shared by both columns (uniform over the octave's pixel, as FAST corners on a
// pyramid level's grid) and a smaller disparity error (0.05 px), with disparities 1.3 px too
// small. On six noise draws the disparity residual places the landmarks closer to the truth
// every time (median error 0.33-0.39 m against 0.39-0.46 m) and the poses closer in sum; both
// forms estimate the offset here (within 0.013 px), so the replays' shrink of the right-column
// estimate (docs/measurements.md) is not this window's.
TEST(SlidingWindowOptimizer, DisparityResidualFitsKeypointNoiseSharedByBothColumns) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  spec.noise_px = 0.0;
  spec.min_depth_m = 10.0;
  spec.max_depth_m = 150.0;
  spec.step_m = 2.0;
  const test::Scene scene = test::MakeScene(spec);
  double column_position_sum = 0.0, disparity_position_sum = 0.0;
  for (uint32_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> pixel(-0.5, 0.5);
    std::normal_distribution<double> gauss(0.0, 1.0);
    WindowProblem measured = scene.initial;
    for (StereoObservation& o : measured.observations) {
      const double keypoint = o.sigma_px * pixel(rng);
      o.uvu.x() += keypoint;
      o.uvu.y() += o.sigma_px * pixel(rng);
      if (o.IsStereo()) o.uvu.z() += keypoint + 0.05 * gauss(rng) + 1.3;
    }
    const auto solve = [&](StereoResidual form) {
      WindowProblem problem = measured;
      problem.disparity_offset.estimate = true;
      WindowOptimizerOptions options = DeterministicOptions();
      options.bundle.max_iterations = 50;
      options.bundle.stereo_residual = form;
      EXPECT_TRUE(Optimize(scene.camera, options, &problem).usable);
      const WindowErrors e = Measure(scene, problem);
      std::printf("seed %u, %s: offset %.4f px, position %.4f m, landmarks %.3f m\n", seed,
                  ToName(form), problem.disparity_offset.value, e.max_position_m,
                  e.median_landmark_error_m);
      EXPECT_NEAR(problem.disparity_offset.value, -1.3, 0.03);
      return e;
    };
    const WindowErrors column = solve(StereoResidual::kRightColumn);
    const WindowErrors disparity = solve(StereoResidual::kDisparity);
    EXPECT_LT(disparity.median_landmark_error_m, column.median_landmark_error_m) << seed;
    column_position_sum += column.max_position_m;
    disparity_position_sum += disparity.max_position_m;
  }
  EXPECT_LT(disparity_position_sum, column_position_sum);
}

TEST(SlidingWindowOptimizer, RecoversPosesWithHostDisparityLandmarks) {
  WindowOptimizerOptions options = DeterministicOptions();
  options.host_disparity_landmarks = true;
  ExpectAccurateWindow(options, 0.015, 0.005);
}

// The warm start of a run whose offset is not known yet: landmarks triangulated from the
// measured (offset) disparities. World points have to walk along their rays to follow the offset;
// anchored landmarks move with it, so the solve needs no more iterations (on this scene 4
// against 8; on the 600-frame highway replay with every second frame a keyframe the window
// estimate reached -1.02 px instead of -0.34 px).
TEST(SlidingWindowOptimizer, HostDisparityLandmarksFollowTheOffset) {
  test::SceneSpec spec;
  spec.outlier_fraction = 0.0;
  spec.min_depth_m = 10.0;
  spec.max_depth_m = 150.0;
  const test::Scene scene = test::MakeScene(spec);
  WindowProblem shifted = scene.initial;
  for (StereoObservation& o : shifted.observations) {
    if (o.IsStereo()) o.uvu.z() += 1.3;
  }
  const auto kf_index = shifted.KeyframeIndex();
  const auto lm_index = shifted.LandmarkIndex();
  std::vector<char> placed(shifted.landmarks.size(), 0);
  const double fx_b = scene.camera.fx * scene.camera.baseline;
  for (const StereoObservation& o : shifted.observations) {
    const int lm = lm_index.at(o.landmark_id);
    const double disparity = o.uvu.x() - o.uvu.z();
    if (placed[lm] || !o.IsStereo() || disparity <= 0.5) continue;
    const double z = fx_b / disparity;
    const Eigen::Vector3d p_c((o.uvu.x() - scene.camera.cx) * z / scene.camera.fx,
                              (o.uvu.y() - scene.camera.cy) * z / scene.camera.fy, z);
    shifted.landmarks[lm].p_w = shifted.keyframes[kf_index.at(o.keyframe_id)].T_c_w.inverse() * p_c;
    placed[lm] = 1;
  }
  const auto solve = [&](bool anchored, int* iterations) {
    WindowProblem problem = shifted;
    problem.disparity_offset.estimate = true;
    WindowOptimizerOptions options = DeterministicOptions();
    options.host_disparity_landmarks = anchored;
    const WindowSolveSummary summary = Optimize(scene.camera, options, &problem);
    EXPECT_TRUE(summary.usable) << summary.message;
    std::printf("%s landmarks: offset %.3f px after %d iterations\n",
                anchored ? "anchored" : "world", problem.disparity_offset.value,
                summary.iterations);
    *iterations = summary.iterations;
    return problem.disparity_offset.value;
  };
  int world_iterations = 0, anchored_iterations = 0;
  EXPECT_NEAR(solve(false, &world_iterations), -1.3, 0.1);
  EXPECT_NEAR(solve(true, &anchored_iterations), -1.3, 0.1);
  EXPECT_LE(anchored_iterations, world_iterations);
}

// The key each field is bound to is checked in odometry_config_test.cc.
TEST(WindowOptimizerOptions, ValidateNamesTheField) {
  WindowOptimizerOptions options;
  EXPECT_NO_THROW(options.Validate());
  options.bundle.chi2_threshold = -1.0;
  try {
    options.Validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.bundle.chi2_threshold) << e.what();
  }
  options = WindowOptimizerOptions();
  options.bundle.loss_scale = 0.0;
  EXPECT_THROW(options.Validate(), InputError);
  options = WindowOptimizerOptions();
  options.bundle.max_landmark_depth = 0.05;
  try {
    options.Validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.bundle.max_landmark_depth);
    EXPECT_EQ(e.other(), &options.bundle.min_landmark_depth);
  }
  options = WindowOptimizerOptions();
  options.max_solver_time_s = std::numeric_limits<double>::infinity();
  try {
    options.Validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.max_solver_time_s);
    EXPECT_STREQ(e.what(), "must be finite (<= 0 disables the limit)");
  }
}

}  // namespace
}  // namespace stereovo
