#include "apps/calib_check_verdict.h"

#include <cmath>
#include <cstdarg>
#include <cstdio>

#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

std::string Format(const char* format, ...) __attribute__((format(printf, 1, 2)));
std::string Format(const char* format, ...) {
  char buf[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buf, sizeof(buf), format, args);
  va_end(args);
  return buf;
}

// The numbers of the right camera's calibration, as the source states them. For raw cameras the
// pixel amounts are of the rectified images, about those of the raw ones (similar focal length).
struct RightCameraNames {
  std::string cx;        // principal point, horizontal
  std::string cy;        // principal point, vertical
  std::string fy;        // vertical focal length
  std::string rotation;  // its rotation against the left camera
  bool raw = false;      // rectified on load: "about" the raw pixels
};

RightCameraNames NamesOf(CalibrationSource source, const std::string& cam) {
  const std::string file = "calib_cam_to_cam.txt ";
  switch (source) {
    case CalibrationSource::kEurocSensorYaml:
      return {"cam1/sensor.yaml intrinsics[2]", "cam1/sensor.yaml intrinsics[3]",
              "cam1/sensor.yaml intrinsics[1]", "cam1's T_BS against cam0's", true};
    case CalibrationSource::kKalibrCamchain:
      return {"camchain cam1 intrinsics[2]", "camchain cam1 intrinsics[3]",
              "camchain cam1 intrinsics[1]", "camchain cam1 T_cn_cnm1", true};
    case CalibrationSource::kKittiRawRectified:
      return {file + "P_rect_" + cam + "[0][2]", file + "P_rect_" + cam + "[1][2]",
              file + "P_rect_" + cam + "[1][1]", "the rectification of the images", false};
    case CalibrationSource::kKittiRawUnrectified:
      return {file + "K_" + cam + "[0][2]", file + "K_" + cam + "[1][2]",
              file + "K_" + cam + "[1][1]", file + "R_" + cam + " (with T_" + cam + ")", true};
    case CalibrationSource::kKittiCalib:
      break;
  }
  return {"calib.txt P1[0][2]", "calib.txt P1[1][2]", "calib.txt P1[1][1]",
          "the rectification of the images", false};
}

const char* TooSmallOrLarge(double stated_minus_true) {
  return stated_minus_true < 0.0 ? "too small" : "too large";
}

// Angle in degrees whose tangent turns `px` into a shift at focal length `focal_px`.
double AngleDeg(double px, double focal_px) {
  return focal_px > 0.0 ? std::atan(std::abs(px) / focal_px) * kRadToDeg : 0.0;
}

// The disparity offset check; appends its clause to off/undetermined/consistent.
CheckOutcome JudgeDisparityOffset(const CalibCheckMeasurements& m, const CalibCheckOptions& o,
                                  const RightCameraNames& names, bool* observable,
                                  std::string* clause) {
  const DisparityOffsetEstimate& d = m.disparity_offset;
  *observable = false;
  if (!d.estimated) {
    if (m.displacement_baselines < m.min_travel_baselines) {
      *clause = Format(
          "disparity offset not observable: too little motion (the camera moved %.2g stereo "
          "baselines from its start, a window solve needs %.3g)",
          m.displacement_baselines, m.min_travel_baselines);
    } else {
      *clause = Format(
          "disparity offset not estimated: no window solve observed it (the camera moved %.3g "
          "stereo baselines from its start)",
          m.displacement_baselines);
    }
    return CheckOutcome::kUndetermined;
  }
  if (!std::isfinite(d.px) || !std::isfinite(d.sigma_px) || d.sigma_px < 0.0) {
    *clause = "disparity offset not observable: the estimate is not finite";
    return CheckOutcome::kUndetermined;
  }
  if (d.sigma_px > o.max_disparity_sigma_px) {
    *clause = Format(
        "disparity offset poorly observed: %+.2f +- %.2f px (sigma above %.2g px; more motion "
        "would pin it down)",
        d.px, d.sigma_px, o.max_disparity_sigma_px);
    return CheckOutcome::kUndetermined;
  }
  *observable = true;
  const double size = std::abs(d.px);
  if (size <= o.min_disparity_offset_px || size <= o.significance_sigmas * d.sigma_px) {
    *clause = Format("disparity offset consistent (%+.2f +- %.2f px)", d.px, d.sigma_px);
    return CheckOutcome::kConsistent;
  }
  // Measured minus implied disparity: negative when the measured ones are too small, i.e. the
  // right image sits further right than the stated principal point puts it, which is stated too
  // small by |offset|.
  const char* direction = TooSmallOrLarge(d.px);
  if (names.raw) {
    *clause = Format(
        "right camera principal point cx (%s) looks about %.2f +- %.2f px %s, or %s is off by "
        "about %.2f deg about the y axis (yaw): measured disparities are %.2f px %s",
        names.cx.c_str(), size, d.sigma_px, direction, names.rotation.c_str(),
        AngleDeg(size, m.focal_px), size, direction);
  } else {
    *clause = Format(
        "right camera principal point cx (%s) looks %.2f +- %.2f px %s: measured disparities "
        "are %.2f px %s",
        names.cx.c_str(), size, d.sigma_px, direction, size, direction);
    if (std::isfinite(m.stated_right_cx_px)) {
      // Stated too small by |offset| when the offset is negative: the value that would match.
      *clause += Format(" (%.2f would match, stated %.2f)", m.stated_right_cx_px - d.px,
                        m.stated_right_cx_px);
    }
  }
  return CheckOutcome::kOff;
}

// A clause when the halves' offsets differ by more than their noise and by over 0.2 px (what the
// sub-pixel matching resolves, as for the offset itself); else empty.
std::string HalvesClause(const CalibCheckMeasurements& m, const CalibCheckOptions& o) {
  const DisparityOffsetEstimate& up = m.upper_half;
  const DisparityOffsetEstimate& low = m.lower_half;
  const double half_difference = SystematicOffsetPx(m);
  const double noise = std::hypot(up.sigma_px, low.sigma_px);
  if (2.0 * half_difference <= o.min_disparity_offset_px ||
      2.0 * half_difference <= o.significance_sigmas * noise) {
    return "";
  }
  return Format(
      "disparity offset not one number over the image: the upper half reads %+.2f +- %.2f px, "
      "the lower half %+.2f +- %.2f px (+- %.2f px systematic in the offset)",
      up.px, up.sigma_px, low.px, low.sigma_px, half_difference);
}

// The exposure time offset check, when it was estimated; else kUndetermined and no clause.
CheckOutcome JudgeTimeOffset(const CalibCheckMeasurements& m, const CalibCheckOptions& o,
                             std::string* clause) {
  const DisparityOffsetEstimate& d = m.disparity_offset;
  if (!d.time_estimated || !std::isfinite(d.time_offset_ms) || !std::isfinite(d.time_sigma_ms)) {
    return CheckOutcome::kUndetermined;
  }
  const double size = std::abs(d.time_offset_ms);
  if (size <= o.min_time_offset_ms || size <= o.significance_sigmas * d.time_sigma_ms) {
    *clause = Format("exposure time offset consistent (%+.2f +- %.2f ms)", d.time_offset_ms,
                     d.time_sigma_ms);
    return CheckOutcome::kConsistent;
  }
  *clause = Format(
      "the right camera's exposure looks %.2f +- %.2f ms %s the left's (independent triggers "
      "or auto-exposure; keep backend.estimate_time_offset on, or synchronise the cameras)",
      size, d.time_sigma_ms, d.time_offset_ms > 0.0 ? "later than" : "earlier than");
  return CheckOutcome::kOff;
}

// The disparity field check, when it was estimated; else kUndetermined and no clause.
CheckOutcome JudgeField(const CalibCheckMeasurements& m, const CalibCheckOptions& o,
                        std::string* clause) {
  const DisparityOffsetEstimate& d = m.disparity_offset;
  const double values[] = {d.field_rows_px, d.field_columns_px};
  const double sigmas[] = {d.field_rows_sigma_px, d.field_columns_sigma_px};
  if (!d.field_estimated) return CheckOutcome::kUndetermined;
  bool off = false;
  for (int i = 0; i < 2; ++i) {
    if (!std::isfinite(values[i]) || !std::isfinite(sigmas[i])) return CheckOutcome::kUndetermined;
    off = off || (std::abs(values[i]) > o.min_field_px &&
                  std::abs(values[i]) > o.significance_sigmas * sigmas[i]);
  }
  if (!off) {
    *clause = Format("disparity field consistent (%+.2f +- %.2f px y^2, %+.2f +- %.2f px -x^2)",
                     values[0], sigmas[0], values[1], sigmas[1]);
    return CheckOutcome::kConsistent;
  }
  *clause = Format(
      "the right image's columns bend by a saddle of %+.2f +- %.2f px y^2 and %+.2f +- %.2f px "
      "-x^2 (x, y from the principal point over the half image), a static bend the offset "
      "alone cannot correct; set backend.disparity_field_rows_px: %.2f and "
      "backend.disparity_field_columns_px: %.2f (ba also estimates it in its windows)",
      values[0], sigmas[0], values[1], sigmas[1], values[0], values[1]);
  return CheckOutcome::kOff;
}

// The row offset check; fills `off` with one clause per finding, or `clause`.
CheckOutcome JudgeRowOffset(const CalibCheckMeasurements& m, const CalibCheckOptions& o,
                            const RightCameraNames& names, std::vector<std::string>* off,
                            std::string* clause) {
  const RowOffsetStats& r = m.row_offset;
  if (r.samples < o.min_row_samples) {
    *clause = Format("row offset not measured: %d stereo matches on %d frames (%d needed)",
                     r.samples, r.frames, o.min_row_samples);
    return CheckOutcome::kUndetermined;
  }
  if (!std::isfinite(r.median_px) || !std::isfinite(r.mad_px) ||
      !std::isfinite(r.slope_u_per_100px) || !std::isfinite(r.slope_v_per_100px)) {
    *clause = "row offset not measured: its statistics are not finite";
    return CheckOutcome::kUndetermined;
  }
  const char* raw_about = names.raw ? "about " : "";
  // Standard error of a median: sqrt(pi/2) sigma / sqrt(n), sigma = 1.4826 MAD. The offsets of
  // neighbouring matches are not independent, so this is a lower bound; the size threshold
  // dominates once there are a few hundred matches.
  const double median_se = 1.2533 * 1.4826 * r.mad_px / std::sqrt(static_cast<double>(r.samples));
  if (std::abs(r.median_px) > o.min_row_offset_px &&
      std::abs(r.median_px) > o.significance_sigmas * median_se) {
    // v_right - v_left > 0: the right image's rows sit lower than its stated cy puts them.
    off->push_back(Format(
        "right camera rows are offset by %+.2f px (v_right - v_left): its cy (%s) looks %s%.2f "
        "px %s, or a rotation about the x axis (pitch) of %.3f deg in %s",
        r.median_px, names.cy.c_str(), raw_about, std::abs(r.median_px),
        TooSmallOrLarge(-r.median_px), AngleDeg(r.median_px, m.focal_px), names.rotation.c_str()));
  }
  // dy = b (u - cx) / 100: a rotation about the optical axis of b / 100 rad.
  if (std::abs(r.slope_u_per_100px) > o.min_row_slope_per_100px) {
    off->push_back(Format(
        "row offset changes by %+.2f px per 100 px across the image: a rotation of the right "
        "camera about its optical axis (roll) of %.3f deg in %s",
        r.slope_u_per_100px, std::atan(std::abs(r.slope_u_per_100px) / 100.0) * kRadToDeg,
        names.rotation.c_str()));
  }
  // dy = c (v - cy) / 100: the right camera's vertical focal length is (1 + c / 100) times the
  // left's, which the stated calibration makes equal.
  if (std::abs(r.slope_v_per_100px) > o.min_row_slope_per_100px) {
    off->push_back(Format(
        "row offset changes by %+.2f px per 100 px down the image: the right camera's vertical "
        "focal length fy (%s) looks %.2f %% %s",
        r.slope_v_per_100px, names.fy.c_str(), std::abs(r.slope_v_per_100px),
        TooSmallOrLarge(-r.slope_v_per_100px)));
  }
  if (!off->empty()) return CheckOutcome::kOff;
  *clause = Format("rows consistent (median %+.3f px, MAD %.3f px, %d matches)", r.median_px,
                   r.mad_px, r.samples);
  return CheckOutcome::kConsistent;
}

}  // namespace

void CalibCheckOptions::Validate() const {
  const auto positive = [](double v, const char* name) {
    if (!(v > 0.0 && std::isfinite(v))) throw InputError(std::string(name) + " must be positive");
  };
  positive(min_disparity_offset_px, "calib-check min_disparity_offset_px");
  positive(significance_sigmas, "calib-check significance_sigmas");
  positive(max_disparity_sigma_px, "calib-check max_disparity_sigma_px");
  positive(min_row_offset_px, "calib-check min_row_offset_px");
  positive(min_row_slope_per_100px, "calib-check min_row_slope_per_100px");
  positive(min_time_offset_ms, "calib-check min_time_offset_ms");
  positive(min_field_px, "calib-check min_field_px");
  if (min_row_samples < 1) throw InputError("calib-check min_row_samples must be at least 1");
}

CalibCheckVerdict JudgeCalibration(const CalibCheckMeasurements& measured,
                                   const CalibCheckOptions& options) {
  options.Validate();
  const RightCameraNames names = NamesOf(measured.source, measured.right_camera);
  CalibCheckVerdict v;
  std::string disparity_clause, rows_clause, time_clause, field_clause;
  std::vector<std::string> rows_off;
  v.disparity_offset = JudgeDisparityOffset(measured, options, names,
                                            &v.disparity_offset_observable, &disparity_clause);
  v.row_offset = JudgeRowOffset(measured, options, names, &rows_off, &rows_clause);
  v.time_offset = JudgeTimeOffset(measured, options, &time_clause);
  v.disparity_field = JudgeField(measured, options, &field_clause);

  if (v.disparity_offset == CheckOutcome::kOff) v.findings.push_back(disparity_clause);
  if (v.time_offset == CheckOutcome::kOff) v.findings.push_back(time_clause);
  if (v.disparity_field == CheckOutcome::kOff) v.findings.push_back(field_clause);
  const std::string halves_clause = HalvesClause(measured, options);
  if (!halves_clause.empty()) v.findings.push_back(halves_clause);
  v.findings.insert(v.findings.end(), rows_off.begin(), rows_off.end());
  for (const CheckOutcome outcome : {CheckOutcome::kUndetermined, CheckOutcome::kConsistent}) {
    if (v.disparity_offset == outcome) v.findings.push_back(disparity_clause);
    if (v.row_offset == outcome) v.findings.push_back(rows_clause);
  }
  if (v.time_offset == CheckOutcome::kConsistent) v.findings.push_back(time_clause);
  if (v.disparity_field == CheckOutcome::kConsistent) v.findings.push_back(field_clause);
  if (v.disparity_offset == CheckOutcome::kConsistent &&
      v.row_offset == CheckOutcome::kConsistent && v.time_offset != CheckOutcome::kOff &&
      v.disparity_field != CheckOutcome::kOff && halves_clause.empty()) {
    v.line = "consistent";
    return v;
  }
  for (const std::string& f : v.findings) v.line += (v.line.empty() ? "" : "; ") + f;
  return v;
}

double SystematicOffsetPx(const CalibCheckMeasurements& m) {
  const DisparityOffsetEstimate& up = m.upper_half;
  const DisparityOffsetEstimate& low = m.lower_half;
  if (!up.estimated || !low.estimated || !std::isfinite(up.px) || !std::isfinite(low.px)) {
    return 0.0;
  }
  return 0.5 * std::abs(up.px - low.px);
}

double TotalOffsetSigmaPx(const CalibCheckMeasurements& m) {
  return std::hypot(m.disparity_offset.sigma_px, SystematicOffsetPx(m));
}

std::string DescribeCalibCheckThresholds(const CalibCheckOptions& o) {
  return Format(
      "Thresholds: the disparity offset is off when |offset| > %.2g px and > %.3g sigma\n"
      "(consistent within max(%.2g px, %.3g sigma)), poorly observed when sigma > %.2g px; the "
      "rows\n"
      "are off when |median| > %.2g px (and > %.3g standard errors), or when the offset changes "
      "by\n"
      "more than %.2g px per 100 px across the image (roll) or down it (vertical focal length);\n"
      "they are not checked with fewer than %d stereo matches. An estimated exposure time\n"
      "offset is off when |offset| > %.2g ms and > %.3g sigma; the disparity field when a\n"
      "coefficient is > %.2g px and > %.3g sigma.",
      o.min_disparity_offset_px, o.significance_sigmas, o.min_disparity_offset_px,
      o.significance_sigmas, o.max_disparity_sigma_px, o.min_row_offset_px, o.significance_sigmas,
      o.min_row_slope_per_100px, o.min_row_samples, o.min_time_offset_ms, o.significance_sigmas,
      o.min_field_px, o.significance_sigmas);
}

}  // namespace stereovo
