#include "backend/disparity_offset.h"

#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

// A window of `keyframes` keyframes `step_m` apart along z, with stereo observations whose
// disparities run from `min_disparity` to `max_disparity`.
WindowProblem Window(int keyframes, double step_m, double min_disparity, double max_disparity) {
  WindowProblem p;
  for (int k = 0; k < keyframes; ++k) {
    WindowKeyframe kf;
    kf.id = 10 + k;
    kf.T_c_w = Pose(Eigen::Translation3d(0.0, 0.0, -step_m * k));
    p.keyframes.push_back(kf);
  }
  for (int i = 0; i < 200; ++i) {
    StereoObservation o;
    const double d = min_disparity + (max_disparity - min_disparity) * i / 199.0;
    o.uvu = Eigen::Vector3d(600.0, 200.0, 600.0 - d);
    p.observations.push_back(o);
  }
  return p;
}

DisparityOffsetOptions Enabled() { return DisparityOffsetOptions{}; }  // the default: on

TEST(DisparityOffsetTracker, DisabledLeavesTheWindowAlone) {
  DisparityOffsetOptions off;
  off.estimate = false;
  DisparityOffsetTracker tracker(off, 0.54);
  const DisparityOffsetTerm term = tracker.TermFor(Window(8, 1.0, 2.0, 60.0));
  EXPECT_FALSE(term.used());
  EXPECT_FALSE(tracker.RefinementTerm().used());
  EXPECT_FALSE(tracker.Estimate().estimated);
}

TEST(DisparityOffsetTracker, TheConfiguredOffsetIsTheStart) {
  const WindowProblem window = Window(8, 1.0, 2.0, 60.0);
  // Not estimated: a constant in every window and refinement block, and in the frontend.
  DisparityOffsetOptions held;
  held.estimate = false;
  held.offset_px = -1.2;
  DisparityOffsetTracker fixed(held, 0.54);
  EXPECT_EQ(fixed.value(), -1.2);
  EXPECT_TRUE(fixed.TermFor(window).used());
  EXPECT_FALSE(fixed.TermFor(window).estimate);
  EXPECT_EQ(fixed.TermFor(window).value, -1.2);
  EXPECT_EQ(fixed.RefinementTerm().value, -1.2);
  EXPECT_FALSE(fixed.Estimate().estimated);
  // Estimated: the first window starts from it and is drawn towards it, then the windows decide.
  DisparityOffsetOptions options = Enabled();
  options.offset_px = -1.2;
  DisparityOffsetTracker tracker(options, 0.54);
  WindowProblem w = window;
  w.disparity_offset = tracker.TermFor(w);
  EXPECT_EQ(w.disparity_offset.value, -1.2);
  EXPECT_EQ(w.disparity_offset.prior, -1.2);
  w.disparity_offset.value = -0.9;
  tracker.Add(w);
  EXPECT_EQ(tracker.value(), -0.9);
  EXPECT_EQ(tracker.Estimate().px, -0.9);
}

TEST(DisparityOffsetTracker, EstimatesOnlyWhereMotionAndDepthsAllowIt) {
  DisparityOffsetTracker tracker(Enabled(), 0.54);
  EXPECT_TRUE(tracker.TermFor(Window(8, 1.0, 2.0, 60.0)).estimate);
  // Standing still (7 cm in all): stereo alone cannot tell an offset from the depths.
  EXPECT_FALSE(tracker.TermFor(Window(8, 0.01, 2.0, 60.0)).estimate);
  // One depth: an offset is then a scale of the trajectory.
  EXPECT_FALSE(tracker.TermFor(Window(8, 1.0, 10.0, 12.0)).estimate);
  EXPECT_FALSE(tracker.TermFor(Window(1, 1.0, 2.0, 60.0)).estimate);
}

TEST(DisparityOffsetTracker, TheEstimateIsTheMedianOfTheWindows) {
  DisparityOffsetTracker tracker(Enabled(), 0.54);
  WindowProblem still = Window(8, 0.0, 2.0, 60.0);
  still.disparity_offset = tracker.TermFor(still);
  still.disparity_offset.value = 5.0;  // not estimated: not taken
  tracker.Add(still);
  EXPECT_FALSE(tracker.Estimate().estimated);
  EXPECT_EQ(tracker.value(), 0.0);

  const double values[] = {-1.2,  -1.4,  -1.3, 3.0,   -1.25, -1.35, -1.3, -1.3,
                           -1.28, -1.32, -1.3, -1.31, -1.29, -1.3,  -1.3, -1.3};
  int i = 0;
  for (double v : values) {
    WindowProblem w = Window(8, 1.0, 2.0, 60.0);
    for (WindowKeyframe& k : w.keyframes) k.id += 4 * i;
    w.disparity_offset = tracker.TermFor(w);
    ASSERT_TRUE(w.disparity_offset.estimate);
    EXPECT_EQ(w.disparity_offset.value, tracker.value());
    w.disparity_offset.value = v;
    tracker.Add(w);
    ++i;
  }
  const DisparityOffsetEstimate e = tracker.Estimate();
  EXPECT_TRUE(e.estimated);
  EXPECT_DOUBLE_EQ(e.px, -1.3);  // the outlier 3.0 does not move it
  EXPECT_EQ(e.windows_used, 16);
  EXPECT_EQ(e.frames_used, 8 + 15 * 4);
  EXPECT_GT(e.sigma_px, 0.0);
  EXPECT_LT(e.sigma_px, 0.1);
  EXPECT_DOUBLE_EQ(tracker.RefinementTerm().value, -1.3);
  EXPECT_TRUE(tracker.RefinementTerm().estimate);
}

TEST(DisparityOffsetTracker, TimeOffsetOnlyWhenAskedFor) {
  DisparityOffsetTracker plain(Enabled(), 0.54);
  const WindowProblem window = Window(8, 1.0, 2.0, 60.0);
  EXPECT_FALSE(plain.TermFor(window).estimate_time);
  EXPECT_FALSE(plain.RefinementTerm().estimate_time);

  DisparityOffsetOptions timed = Enabled();
  timed.estimate_time_offset = true;
  timed.time_offset_prior_sigma_ms = 3.0;
  DisparityOffsetTracker tracker(timed, 0.54);
  // Not where the disparity offset is not observable either.
  EXPECT_FALSE(tracker.TermFor(Window(8, 0.01, 2.0, 60.0)).estimate_time);
  const double taus[] = {0.9, 1.1, 1.0, 5.0, 1.2, 0.95, 1.05, 0.8, 1.0, 1.0};
  int i = 0;
  for (double tau : taus) {
    WindowProblem w = Window(8, 1.0, 2.0, 60.0);
    for (WindowKeyframe& k : w.keyframes) k.id += 4 * i++;
    w.disparity_offset = tracker.TermFor(w);
    ASSERT_TRUE(w.disparity_offset.estimate_time);
    EXPECT_EQ(w.disparity_offset.time_prior_ms, tracker.time_offset_ms());
    EXPECT_EQ(w.disparity_offset.time_prior_sigma_ms, 3.0);
    w.disparity_offset.value = -0.5;
    w.disparity_offset.time_offset_ms = tau;
    tracker.Add(w);
  }
  const DisparityOffsetEstimate e = tracker.Estimate();
  EXPECT_TRUE(e.time_estimated);
  EXPECT_DOUBLE_EQ(e.time_offset_ms, 1.0);  // the median: the outlier 5.0 does not move it
  EXPECT_GT(e.time_sigma_ms, 0.0);
  EXPECT_LT(e.time_sigma_ms, 0.2);
  EXPECT_DOUBLE_EQ(e.px, -0.5);
  EXPECT_DOUBLE_EQ(tracker.RefinementTerm().time_offset_ms, 1.0);
  EXPECT_TRUE(tracker.RefinementTerm().estimate_time);
}

// The field: the configured coefficients in every term (also with the offset not estimated), and
// with estimate_field each window's prior centred on the median of the windows' estimates so far.
TEST(DisparityOffsetTracker, TheFieldIsTheMedianOfTheWindows) {
  const WindowProblem window = Window(8, 1.0, 2.0, 60.0);
  DisparityOffsetOptions held;
  held.estimate = false;
  held.field_rows_px = 0.8;
  held.field_columns_px = 0.6;
  DisparityOffsetTracker fixed(held, 0.54);
  EXPECT_TRUE(fixed.TermFor(window).field_used());
  EXPECT_FALSE(fixed.TermFor(window).estimate_field);
  EXPECT_EQ(fixed.RefinementTerm().field_rows_px, 0.8);
  EXPECT_EQ(fixed.field_columns_px(), 0.6);
  EXPECT_FALSE(fixed.Estimate().field_estimated);
  // Estimated by default; with estimate_field off and no coefficients there is no field.
  EXPECT_TRUE(DisparityOffsetTracker(Enabled(), 0.54).TermFor(window).estimate_field);
  DisparityOffsetOptions no_field = Enabled();
  no_field.estimate_field = false;
  DisparityOffsetTracker plain(no_field, 0.54);
  EXPECT_FALSE(plain.TermFor(window).field_used());

  DisparityOffsetOptions options = Enabled();
  options.estimate_field = true;
  options.field_prior_sigma_px = 0.7;
  options.field_rows_px = 0.5;
  DisparityOffsetTracker tracker(options, 0.54);
  EXPECT_FALSE(tracker.TermFor(Window(8, 0.01, 2.0, 60.0)).estimate_field);
  const double rows[] = {0.9, 1.1, 1.0, 4.0, 1.2, 0.95, 1.05, 0.8, 1.0, 1.0};
  for (int i = 0; i < 10; ++i) {
    WindowProblem w = Window(8, 1.0, 2.0, 60.0);
    for (WindowKeyframe& k : w.keyframes) k.id += 4 * i;
    w.disparity_offset = tracker.TermFor(w);
    ASSERT_TRUE(w.disparity_offset.estimate_field);
    EXPECT_EQ(w.disparity_offset.field_prior_rows_px, tracker.field_rows_px());
    EXPECT_EQ(w.disparity_offset.field_rows_px, tracker.field_rows_px());
    EXPECT_EQ(w.disparity_offset.field_prior_sigma_px, 0.7);
    if (i == 0) {
      EXPECT_EQ(w.disparity_offset.field_prior_rows_px, 0.5);
    }
    w.disparity_offset.value = -0.5;
    w.disparity_offset.field_rows_px = rows[i];
    w.disparity_offset.field_columns_px = 0.1 * i;
    tracker.Add(w);
  }
  const DisparityOffsetEstimate e = tracker.Estimate();
  EXPECT_TRUE(e.field_estimated);
  EXPECT_DOUBLE_EQ(e.field_rows_px, 1.0);  // the median: the outlier 4.0 does not move it
  EXPECT_DOUBLE_EQ(e.field_columns_px, 0.45);
  EXPECT_GT(e.field_rows_sigma_px, 0.0);
  EXPECT_LT(e.field_rows_sigma_px, 0.2);
  EXPECT_TRUE(tracker.RefinementTerm().estimate_field);
  EXPECT_DOUBLE_EQ(tracker.RefinementTerm().field_rows_px, 1.0);
  // A window whose field is not finite adds nothing.
  WindowProblem bad = Window(8, 1.0, 2.0, 60.0);
  bad.disparity_offset = tracker.TermFor(bad);
  bad.disparity_offset.field_columns_px = std::numeric_limits<double>::quiet_NaN();
  tracker.Add(bad);
  EXPECT_DOUBLE_EQ(tracker.Estimate().field_columns_px, 0.45);
}

// The key each field is bound to is checked in odometry_config_test.cc.
// The profile's bands are named in pixels of the image, and each is the median of the windows'
// readings of it; a band no window could read stays unestimated.
TEST(DisparityOffsetTracker, TheProfileIsTheMedianOfEachBandsReadings) {
  DisparityOffsetOptions options = Enabled();
  options.profile_rows = 3;
  options.profile_columns = 2;
  DisparityOffsetTracker tracker(options, 0.54, 1241, 376);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<std::vector<double>> rows = {{0.5, 0.1, nan}, {0.7, 0.2, nan}, {0.6, 0.0, nan}};
  for (const std::vector<double>& reading : rows) {
    WindowProblem w = Window(8, 1.0, 2.0, 60.0);
    w.disparity_offset = tracker.TermFor(w);
    ASSERT_TRUE(w.disparity_offset.estimate);
    EXPECT_EQ(w.disparity_offset.profile_rows, 3);
    EXPECT_EQ(w.disparity_offset.profile_columns, 2);
    w.disparity_offset.value = 0.3;
    w.disparity_offset.row_profile = reading;
    w.disparity_offset.column_profile = {-0.4, 0.4};
    tracker.Add(w);
  }
  const DisparityOffsetEstimate e = tracker.Estimate();
  ASSERT_EQ(e.row_profile.size(), 3u);
  ASSERT_EQ(e.column_profile.size(), 2u);
  EXPECT_EQ(e.row_profile[0].begin_px, 0);
  EXPECT_EQ(e.row_profile[0].end_px, 126);
  EXPECT_EQ(e.row_profile[2].begin_px, 251);
  EXPECT_EQ(e.row_profile[2].end_px, 376);
  EXPECT_DOUBLE_EQ(e.row_profile[0].px, 0.6);
  EXPECT_DOUBLE_EQ(e.row_profile[1].px, 0.1);
  EXPECT_EQ(e.row_profile[1].windows, 3);
  EXPECT_FALSE(e.row_profile[2].estimated);
  EXPECT_EQ(e.row_profile[2].windows, 0);
  EXPECT_EQ(e.column_profile[1].begin_px, 621);
  EXPECT_DOUBLE_EQ(e.column_profile[1].px, 0.4);
  // A refinement block measures no profile, and without profile options a window asks for none.
  EXPECT_EQ(tracker.RefinementTerm().profile_rows, 0);
  DisparityOffsetTracker plain(Enabled(), 0.54);
  EXPECT_EQ(plain.TermFor(Window(8, 1.0, 2.0, 60.0)).profile_rows, 0);
  EXPECT_TRUE(plain.Estimate().row_profile.empty());
}

// Options with one field set to `value` fail Validate() naming that field.
template <typename T>
void ExpectRejected(T DisparityOffsetOptions::*field, T value) {
  DisparityOffsetOptions o;
  o.*field = value;
  try {
    o.Validate();
    FAIL() << "expected OptionError for " << value;
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &(o.*field)) << value;
  }
}

TEST(DisparityOffsetOptions, ValidateNamesTheField) {
  ExpectRejected(&DisparityOffsetOptions::prior_sigma_px, 0.0);
  ExpectRejected(&DisparityOffsetOptions::time_offset_prior_sigma_ms, -1.0);
  ExpectRejected(&DisparityOffsetOptions::offset_px, -101.0);
  ExpectRejected(&DisparityOffsetOptions::field_columns_px,
                 std::numeric_limits<double>::infinity());
  ExpectRejected(&DisparityOffsetOptions::field_prior_sigma_px, 0.0);
  for (const int bands : {-1, DisparityOffsetOptions::kMaxProfileBands + 1}) {
    ExpectRejected(&DisparityOffsetOptions::profile_columns, bands);
  }
}

}  // namespace
}  // namespace stereovo
