#pragma once

#include <array>
#include <limits>
#include <string>
#include <vector>

#include "backend/odometry.h"
#include "core/util/enum_names.h"
#include "frontend/diagnostics/row_offset.h"

namespace stereovo {

// The verdict of `stereovo calib-check`: from the disparity offset the window solves estimated
// (backend DisparityOffsetEstimate) and the row offsets of stereo matches (RowOffsetStats), which
// number of the stated calibration looks off and by how much, or that it is consistent.

// Where the calibration came from, to name its numbers: a KITTI calib.txt (rectified images), a
// EuRoC cam1/sensor.yaml or a Kalibr camchain (raw cameras rectified on load), a KITTI raw
// day's calib_cam_to_cam.txt of a rectified drive (P_rect_01) or of an unrectified one (K_01,
// R_01, rectified on load).
enum class CalibrationSource {
  kKittiCalib,
  kEurocSensorYaml,
  kKalibrCamchain,
  kKittiRawRectified,
  kKittiRawUnrectified
};
constexpr std::array<EnumName<CalibrationSource>, 5> EnumNames(CalibrationSource) {
  return {{{CalibrationSource::kKittiCalib, "kitti"},
           {CalibrationSource::kEurocSensorYaml, "euroc"},
           {CalibrationSource::kKalibrCamchain, "rig"},
           {CalibrationSource::kKittiRawRectified, "kitti_raw"},
           {CalibrationSource::kKittiRawUnrectified, "kitti_raw_unrectified"}}};
}

// When a number is called off. A measurement must be beyond both a size that matters and what
// its noise explains; the defaults are the thresholds `calib-check --help` states.
struct CalibCheckOptions {
  // Disparity offset: off when |offset| > min_disparity_offset_px and > significance_sigmas *
  // sigma, i.e. consistent while |offset| <= max(0.2 px, 3 sigma). 0.2 px is about what the
  // sub-pixel stereo matching resolves; 3 sigma keeps a poorly observed offset from being called.
  double min_disparity_offset_px = 0.2;
  double significance_sigmas = 3.0;
  // An estimate less certain than this cannot tell a 1 px offset from none: "poorly observed".
  double max_disparity_sigma_px = 0.5;
  // Row offset (v_right - v_left): off when |median| > min_row_offset_px and > significance_sigmas
  // standard errors of the median. Stereo matching along rows tolerates a few tenths of a pixel;
  // beyond 0.3 px the rectification costs matches and biases the disparities of slanted edges.
  double min_row_offset_px = 0.3;
  // Row offset trend across (roll) or down (vertical scale) the image: off beyond this many px per
  // 100 px, i.e. 0.3 px at 300 px from the principal point, the edge of a 640x480 image.
  double min_row_slope_per_100px = 0.1;
  // Fewer stereo matches than this measured: the rows are not checked.
  int min_row_samples = 100;
  // The right camera's exposure time offset (when estimated, backend.estimate_time_offset): off
  // when |offset| > min_time_offset_ms and > significance_sigmas * sigma. 0.3 ms moves the right
  // image by 0.1 px in a 0.46 rad/s turn at KITTI's focal length.
  double min_time_offset_ms = 0.3;
  // The disparity field (when estimated): off when either coefficient exceeds min_field_px and
  // significance_sigmas of its sigma. 0.2 px, as the offset: what the sub-pixel matching resolves.
  double min_field_px = 0.2;

  // Throws InputError naming the field.
  void Validate() const;
};

// What a check measured, and about what.
struct CalibCheckMeasurements {
  DisparityOffsetEstimate disparity_offset;
  // The same estimated from the features of the image's upper and lower halves alone (above and
  // below the principal point's row; not estimated when not measured). Where they disagree the
  // offset is not one number over the image: half their difference is a systematic uncertainty
  // of disparity_offset, which its sigma (the spread of the window estimates) does not hold.
  DisparityOffsetEstimate upper_half, lower_half;
  RowOffsetStats row_offset;
  double focal_px = 0.0;  // the rectified camera's, to turn pixels into angles
  // The right camera's principal point column as the calibration states it (KITTI P1[0][2]);
  // NaN when the calibration has no such number (raw rigs): the verdict then names no value.
  double stated_right_cx_px = std::numeric_limits<double>::quiet_NaN();
  // How far the camera got from its first position, in stereo baselines (the largest distance,
  // which a resting camera's jitter does not add up in as in a path length), and the travel a
  // window solve needs to observe the offset (DisparityOffsetOptions::min_travel_baselines):
  // tells "too little motion" from other reasons for an offset that was not estimated.
  double displacement_baselines = 0.0;
  double min_travel_baselines = 4.0;
  CalibrationSource source = CalibrationSource::kKittiCalib;
  // KITTI raw: the right camera's number in calib_cam_to_cam.txt (01, or 03 for the colour pair).
  std::string right_camera = "01";
};

// The outcome of one check.
enum class CheckOutcome { kConsistent, kOff, kUndetermined };
constexpr std::array<EnumName<CheckOutcome>, 3> EnumNames(CheckOutcome) {
  return {{{CheckOutcome::kConsistent, "consistent"},
           {CheckOutcome::kOff, "off"},
           {CheckOutcome::kUndetermined, "undetermined"}}};
}

struct CalibCheckVerdict {
  // Estimated, finite, and with sigma <= max_disparity_sigma_px.
  bool disparity_offset_observable = false;
  CheckOutcome disparity_offset = CheckOutcome::kUndetermined;
  CheckOutcome row_offset = CheckOutcome::kUndetermined;
  // kUndetermined (and no clause) when the time offset was not estimated.
  CheckOutcome time_offset = CheckOutcome::kUndetermined;
  // kUndetermined (and no clause) when the disparity field was not estimated.
  CheckOutcome disparity_field = CheckOutcome::kUndetermined;
  // One clause per finding: what looks off first, then what could not be checked, then what is
  // consistent (only when something else is not).
  std::vector<std::string> findings;
  // "consistent" when both checks are, otherwise the findings joined by "; ".
  std::string line;
};

CalibCheckVerdict JudgeCalibration(const CalibCheckMeasurements& measured,
                                   const CalibCheckOptions& options = {});

// Half the difference of the halves' offsets (0 unless both were estimated), and the offset's
// whole uncertainty: its sigma and that, in quadrature.
double SystematicOffsetPx(const CalibCheckMeasurements& measured);
double TotalOffsetSigmaPx(const CalibCheckMeasurements& measured);

// The thresholds in words, for the command's --help.
std::string DescribeCalibCheckThresholds(const CalibCheckOptions& options = {});

}  // namespace stereovo
