#include "apps/calib_check_verdict.h"

#include <cmath>
#include <limits>
#include <string>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

// A well-calibrated KITTI-like pair seen over a drive: the offset estimated near zero, rows that
// agree to noise.
CalibCheckMeasurements Consistent() {
  CalibCheckMeasurements m;
  m.disparity_offset.estimated = true;
  m.disparity_offset.px = -0.05;
  m.disparity_offset.sigma_px = 0.04;
  m.disparity_offset.windows_used = 30;
  m.disparity_offset.frames_used = 40;
  m.row_offset.frames = 40;
  m.row_offset.samples = 5000;
  m.row_offset.median_px = 0.01;
  m.row_offset.median_abs_px = 0.06;
  m.row_offset.mad_px = 0.06;
  m.row_offset.slope_u_per_100px = -0.002;
  m.row_offset.slope_v_per_100px = 0.004;
  m.focal_px = 718.856;
  m.displacement_baselines = 70.0;
  m.source = CalibrationSource::kKittiCalib;
  return m;
}

bool Contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

TEST(CalibCheckVerdict, ConsistentCalibration) {
  const CalibCheckVerdict v = JudgeCalibration(Consistent());
  EXPECT_EQ(v.line, "consistent");
  EXPECT_TRUE(v.disparity_offset_observable);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kConsistent);
  EXPECT_EQ(v.row_offset, CheckOutcome::kConsistent);
  ASSERT_EQ(v.findings.size(), 2u);  // both consistent clauses, for the human report
}

// Estimated only with backend.estimate_time_offset: no clause without it; consistent within
// max(0.3 ms, 3 sigma); otherwise late or early named with its size.
TEST(CalibCheckVerdict, ExposureTimeOffsetWhenEstimated) {
  CalibCheckMeasurements m = Consistent();
  EXPECT_EQ(JudgeCalibration(m).time_offset, CheckOutcome::kUndetermined);
  m.disparity_offset.time_estimated = true;
  m.disparity_offset.time_offset_ms = 0.25;
  m.disparity_offset.time_sigma_ms = 0.05;
  CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.time_offset, CheckOutcome::kConsistent);
  EXPECT_EQ(v.line, "consistent");
  ASSERT_EQ(v.findings.size(), 3u);
  EXPECT_TRUE(Contains(v.findings[2], "exposure time offset consistent (+0.25 +- 0.05 ms)"))
      << v.findings[2];
  m.disparity_offset.time_offset_ms = 2.0;
  m.disparity_offset.time_sigma_ms = 0.8;  // within 3 sigma
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");
  m.disparity_offset.time_sigma_ms = 0.15;
  v = JudgeCalibration(m);
  EXPECT_EQ(v.time_offset, CheckOutcome::kOff);
  EXPECT_TRUE(Contains(v.line, "exposure looks 2.00 +- 0.15 ms later than the left's")) << v.line;
  m.disparity_offset.time_offset_ms = -2.0;
  EXPECT_TRUE(Contains(JudgeCalibration(m).line, "earlier than the left's"));
}

// Estimated by calib-check: consistent while both coefficients are within max(0.2 px, 3 sigma);
// otherwise the saddle named with its size and the keys that take it.
TEST(CalibCheckVerdict, DisparityFieldWhenEstimated) {
  CalibCheckMeasurements m = Consistent();
  EXPECT_EQ(JudgeCalibration(m).disparity_field, CheckOutcome::kUndetermined);
  m.disparity_offset.field_estimated = true;
  m.disparity_offset.field_rows_px = 0.15;
  m.disparity_offset.field_rows_sigma_px = 0.02;
  m.disparity_offset.field_columns_px = -0.5;
  m.disparity_offset.field_columns_sigma_px = 0.3;  // within 3 sigma
  CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.disparity_field, CheckOutcome::kConsistent);
  EXPECT_EQ(v.line, "consistent");
  ASSERT_EQ(v.findings.size(), 3u);
  EXPECT_TRUE(Contains(v.findings[2], "disparity field consistent (+0.15 +- 0.02 px y^2, -0.50"))
      << v.findings[2];
  m.disparity_offset.field_rows_px = 0.78;
  m.disparity_offset.field_rows_sigma_px = 0.06;
  m.disparity_offset.field_columns_px = 0.68;
  m.disparity_offset.field_columns_sigma_px = 0.07;
  v = JudgeCalibration(m);
  EXPECT_EQ(v.disparity_field, CheckOutcome::kOff);
  EXPECT_TRUE(Contains(v.line, "bend by a saddle of +0.78 +- 0.06 px y^2 and +0.68 +- 0.07 px"))
      << v.line;
  EXPECT_TRUE(Contains(v.line,
                       "backend.disparity_field_rows_px: 0.78 and "
                       "backend.disparity_field_columns_px: 0.68"))
      << v.line;
  m.disparity_offset.field_columns_sigma_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(JudgeCalibration(m).disparity_field, CheckOutcome::kUndetermined);
}

// The halves of the image: half their difference is a systematic uncertainty of the offset; a
// clause when they differ beyond their noise and 0.2 px.
TEST(CalibCheckVerdict, HalvesThatDisagreeAreNamed) {
  CalibCheckMeasurements m = Consistent();
  EXPECT_EQ(SystematicOffsetPx(m), 0.0);  // not measured
  EXPECT_DOUBLE_EQ(TotalOffsetSigmaPx(m), 0.04);
  m.upper_half.estimated = m.lower_half.estimated = true;
  m.upper_half.px = -0.02;
  m.upper_half.sigma_px = 0.02;
  m.lower_half.px = -0.12;
  m.lower_half.sigma_px = 0.05;
  EXPECT_NEAR(SystematicOffsetPx(m), 0.05, 1e-12);
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");  // 0.1 px apart: below 0.2 px
  m.upper_half.px = 0.54;
  m.lower_half.px = -0.39;
  EXPECT_NEAR(SystematicOffsetPx(m), 0.465, 1e-12);
  EXPECT_NEAR(TotalOffsetSigmaPx(m), std::hypot(0.04, 0.465), 1e-12);
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_NE(v.line, "consistent");
  EXPECT_TRUE(Contains(v.line,
                       "not one number over the image: the upper half reads +0.54 +- "
                       "0.02 px, the lower half -0.39 +- 0.05 px (+- 0.47 px systematic"))
      << v.line;
  m.upper_half.sigma_px = m.lower_half.sigma_px = 0.5;  // within their noise
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");
}

TEST(CalibCheckVerdict, OffsetWithinThreeSigmaOrTheFloorIsConsistent) {
  CalibCheckMeasurements m = Consistent();
  m.disparity_offset.px = -0.19;  // below 0.2 px, though 4.75 sigma
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");
  m.disparity_offset.px = 0.9;  // above 0.2 px, but within 3 sigma
  m.disparity_offset.sigma_px = 0.31;
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");
}

TEST(CalibCheckVerdict, NegativeDisparityOffsetNamesP1CxTooSmall) {
  CalibCheckMeasurements m = Consistent();
  m.disparity_offset.px = -1.30;
  m.disparity_offset.sigma_px = 0.05;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kOff);
  EXPECT_EQ(v.row_offset, CheckOutcome::kConsistent);
  EXPECT_EQ(v.findings.front(),
            "right camera principal point cx (calib.txt P1[0][2]) looks 1.30 +- 0.05 px too "
            "small: measured disparities are 1.30 px too small");
  EXPECT_EQ(v.line.rfind(v.findings.front(), 0), 0u) << v.line;
  EXPECT_TRUE(Contains(v.line, "rows consistent")) << v.line;
  // With the stated value known, the verdict names the value that would match.
  m.stated_right_cx_px = 607.19;
  EXPECT_EQ(JudgeCalibration(m).findings.front(),
            "right camera principal point cx (calib.txt P1[0][2]) looks 1.30 +- 0.05 px too "
            "small: measured disparities are 1.30 px too small (608.49 would match, stated "
            "607.19)");
}

TEST(CalibCheckVerdict, PositiveDisparityOffsetOfARawRigNamesCam1) {
  CalibCheckMeasurements m = Consistent();
  m.source = CalibrationSource::kEurocSensorYaml;
  m.focal_px = 458.0;
  m.disparity_offset.px = 0.80;
  m.disparity_offset.sigma_px = 0.10;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kOff);
  const std::string& f = v.findings.front();
  EXPECT_TRUE(Contains(f, "cam1/sensor.yaml intrinsics[2]")) << f;
  EXPECT_TRUE(Contains(f, "0.80 +- 0.10 px too large")) << f;
  EXPECT_TRUE(Contains(f, "cam1's T_BS")) << f;
  EXPECT_TRUE(Contains(f, "0.10 deg")) << f;  // atan(0.8 / 458)
  EXPECT_FALSE(Contains(f, "calib.txt")) << f;
}

TEST(CalibCheckVerdict, RowOffsetNamesCyOrPitch) {
  CalibCheckMeasurements m = Consistent();
  m.row_offset.median_px = 0.6;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.row_offset, CheckOutcome::kOff);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kConsistent);
  ASSERT_GE(v.findings.size(), 1u);
  const std::string& f = v.findings.front();
  EXPECT_TRUE(Contains(f, "right camera rows are offset by +0.60 px")) << f;
  EXPECT_TRUE(Contains(f, "calib.txt P1[1][2]) looks 0.60 px too small")) << f;
  EXPECT_TRUE(Contains(f, "pitch")) << f;
  EXPECT_TRUE(Contains(v.line, "disparity offset consistent")) << v.line;

  m.row_offset.median_px = -0.29;  // within 0.3 px
  EXPECT_EQ(JudgeCalibration(m).line, "consistent");
}

TEST(CalibCheckVerdict, ARowOffsetTheNoiseExplainsIsNotCalled) {
  CalibCheckMeasurements m = Consistent();
  m.row_offset.samples = 100;
  m.row_offset.median_px = 0.5;
  m.row_offset.mad_px = 1.0;  // standard error 0.19 px: 0.5 px is under 3 of them
  EXPECT_EQ(JudgeCalibration(m).row_offset, CheckOutcome::kConsistent);
}

TEST(CalibCheckVerdict, TrendAcrossTheImageIsRoll) {
  CalibCheckMeasurements m = Consistent();
  m.row_offset.slope_u_per_100px = -0.25;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.row_offset, CheckOutcome::kOff);
  ASSERT_FALSE(v.findings.empty());
  const std::string& f = v.findings.front();
  EXPECT_TRUE(Contains(f, "-0.25 px per 100 px across the image")) << f;
  EXPECT_TRUE(Contains(f, "about its optical axis (roll) of 0.143 deg")) << f;
  EXPECT_FALSE(Contains(v.line, "offset by")) << "no constant offset:\n" << v.line;
}

TEST(CalibCheckVerdict, TrendDownTheImageIsTheVerticalFocalLength) {
  CalibCheckMeasurements m = Consistent();
  m.row_offset.slope_v_per_100px = 0.2;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.row_offset, CheckOutcome::kOff);
  EXPECT_TRUE(Contains(v.line, "fy (calib.txt P1[1][1]) looks 0.20 % too small")) << v.line;
}

TEST(CalibCheckVerdict, SeveralFindingsComeInOneLine) {
  CalibCheckMeasurements m = Consistent();
  m.source = CalibrationSource::kKalibrCamchain;
  m.disparity_offset.px = -2.0;
  m.row_offset.median_px = -0.8;
  m.row_offset.slope_u_per_100px = 0.3;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.findings.size(), 3u);
  EXPECT_EQ(v.line.find('\n'), std::string::npos);
  EXPECT_TRUE(Contains(v.line, "camchain cam1 intrinsics[2]")) << v.line;
  EXPECT_TRUE(Contains(v.line, "rows are offset by -0.80 px")) << v.line;
  EXPECT_TRUE(Contains(v.line, "intrinsics[3]) looks about 0.80 px too large")) << v.line;
  EXPECT_TRUE(Contains(v.line, "(roll)")) << v.line;
}

TEST(CalibCheckVerdict, RestingCameraIsNotObservable) {
  CalibCheckMeasurements m = Consistent();
  m.disparity_offset = DisparityOffsetEstimate();  // estimated = false
  m.displacement_baselines = 0.02;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_FALSE(v.disparity_offset_observable);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kUndetermined);
  EXPECT_EQ(v.row_offset, CheckOutcome::kConsistent);
  EXPECT_EQ(v.line.rfind("disparity offset not observable: too little motion", 0), 0u) << v.line;
  EXPECT_TRUE(Contains(v.line, "rows consistent")) << v.line;
  EXPECT_NE(v.line, "consistent");
}

TEST(CalibCheckVerdict, NotEstimatedDespiteMotionSaysSo) {
  CalibCheckMeasurements m = Consistent();
  m.disparity_offset = DisparityOffsetEstimate();
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_FALSE(v.disparity_offset_observable);
  EXPECT_EQ(v.line.rfind("disparity offset not estimated: no window solve observed it", 0), 0u)
      << v.line;
}

TEST(CalibCheckVerdict, UncertainOrNonFiniteEstimatesAreNotCalled) {
  CalibCheckMeasurements m = Consistent();
  m.disparity_offset.px = -3.0;
  m.disparity_offset.sigma_px = 0.8;
  CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_FALSE(v.disparity_offset_observable);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kUndetermined);
  EXPECT_TRUE(Contains(v.line, "poorly observed: -3.00 +- 0.80 px")) << v.line;

  m.disparity_offset.px = std::numeric_limits<double>::quiet_NaN();
  v = JudgeCalibration(m);
  EXPECT_EQ(v.disparity_offset, CheckOutcome::kUndetermined);
  EXPECT_TRUE(Contains(v.line, "not finite")) << v.line;
}

TEST(CalibCheckVerdict, TooFewMatchesLeaveTheRowsUnchecked) {
  CalibCheckMeasurements m = Consistent();
  m.row_offset.samples = 40;
  m.row_offset.median_px = 2.0;
  const CalibCheckVerdict v = JudgeCalibration(m);
  EXPECT_EQ(v.row_offset, CheckOutcome::kUndetermined);
  EXPECT_TRUE(Contains(v.line, "row offset not measured: 40 stereo matches")) << v.line;
}

TEST(CalibCheckVerdict, OptionsAreValidated) {
  CalibCheckOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.significance_sigmas = 0.0;
  EXPECT_THROW(o.Validate(), InputError);
  o = CalibCheckOptions();
  o.min_row_samples = 0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_TRUE(Contains(DescribeCalibCheckThresholds(), "0.2 px")) << DescribeCalibCheckThresholds();
}

}  // namespace
}  // namespace stereovo
