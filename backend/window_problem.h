#pragma once

#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/se3.h"

namespace stereovo {

// Plain data exchanged between the frontend (which fills it) and the optimizers in this folder
// (which refine it in place). Nothing here depends on how the frontend tracks features.

struct WindowKeyframe {
  int id = 0;
  Pose T_c_w = Pose::Identity();  // world -> camera
  bool fixed = false;             // held constant (gauge, or marginalised-away keyframes)
  // How a static point moves in this camera's frame around the keyframe's time: dp/dt =
  // point_velocity.head(3) x p + point_velocity.tail(3) (rad/s, m/s; from the tracked motion).
  // What a left-right exposure time offset does to the right image follows from it.
  Eigen::Matrix<double, 6, 1> point_velocity = Eigen::Matrix<double, 6, 1>::Zero();
};

struct WindowLandmark {
  int id = 0;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  bool fixed = false;
};

struct StereoObservation {
  int keyframe_id = 0;
  int landmark_id = 0;
  // (u_left, v, u_right) in pixels. u_right < 0 means "no right measurement": the observation
  // is monocular and contributes 2 residuals instead of 3.
  Eigen::Vector3d uvu = Eigen::Vector3d::Zero();
  double sigma_px = 1.0;  // e.g. 1.2^octave for an image-pyramid keypoint
  bool outlier = false;   // set by the optimizer; outliers are ignored on input

  bool IsStereo() const { return uvu.z() >= 0.0; }
};

// The right camera's disparity offset in the stereo residuals (measured minus true disparity,
// px): every measured u_right is taken as u_right + value. With `estimate` the solve refines it
// under the prior N(prior, prior_sigma_px^2) and writes it back; else it is a constant.
//
// time_offset_ms: the right image is exposed this many ms after the left (negative: before).
// A stereo observation's u_right then moves with the image motion of its point over that time,
// flow * time_offset_ms (flow: du_right/dt in px/ms from the keyframe's point_velocity), so it
// is taken as u_right + value - flow * time_offset_ms. With `estimate_time` the solve refines
// it under N(time_prior_ms, time_prior_sigma_ms^2) (only together with `estimate`).
struct DisparityOffsetTerm {
  double value = 0.0;
  bool estimate = false;
  double prior = 0.0;
  double prior_sigma_px = 2.0;
  double time_offset_ms = 0.0;
  bool estimate_time = false;
  double time_prior_ms = 0.0;
  double time_prior_sigma_ms = 2.0;
  // How the offset varies over the image (with estimate; 0: not measured): after the solve, the
  // offsets of profile_rows equal bands of image rows, each with its own offset (a landmark's
  // band: where its stereo observation in its earliest keyframe lies) and the poses shared, are
  // solved for from the solution and written to row_profile, top band first (NaN where a band
  // had too few observations through the offset); the same for profile_columns bands across,
  // left first. The window's own solution (poses, points, value) is that of the solve.
  int profile_rows = 0;
  int profile_columns = 0;
  std::vector<double> row_profile;
  std::vector<double> column_profile;
  // A static field over the image on top of the offset (DisparityFieldBasis): a stereo
  // observation at left pixel (u, v) has its u_right taken as u_right + value + field_rows_px *
  // y^2 - field_columns_px * x^2, x and y its offsets from the principal point over the half image
  // width and height. With `estimate_field` the solve refines both coefficients under the prior
  // N(field_prior_*_px, field_prior_sigma_px^2) (only together with `estimate`); the profile's
  // bands then read what the field leaves.
  double field_rows_px = 0.0;
  double field_columns_px = 0.0;
  bool estimate_field = false;
  double field_prior_rows_px = 0.0;
  double field_prior_columns_px = 0.0;
  double field_prior_sigma_px = 1.0;

  bool used() const { return estimate || value != 0.0 || time_used(); }
  bool time_used() const { return estimate_time || time_offset_ms != 0.0; }
  bool field_used() const {
    return estimate_field || field_rows_px != 0.0 || field_columns_px != 0.0;
  }
};

struct WindowProblem {
  std::vector<WindowKeyframe> keyframes;
  std::vector<WindowLandmark> landmarks;
  std::vector<StereoObservation> observations;
  DisparityOffsetTerm disparity_offset;

  // Index maps from id to position in the vectors above; rebuilt on every call, so call once
  // and keep the result while the vectors are unchanged. Duplicate ids keep the first entry.
  std::unordered_map<int, int> KeyframeIndex() const { return IndexOf(keyframes); }
  std::unordered_map<int, int> LandmarkIndex() const { return IndexOf(landmarks); }

  int NumOutliers() const {
    int n = 0;
    for (const StereoObservation& o : observations) n += o.outlier ? 1 : 0;
    return n;
  }

 private:
  template <typename T>
  static std::unordered_map<int, int> IndexOf(const std::vector<T>& items) {
    std::unordered_map<int, int> index;
    index.reserve(items.size());
    for (size_t i = 0; i < items.size(); ++i) index.emplace(items[i].id, static_cast<int>(i));
    return index;
  }
};

}  // namespace stereovo
