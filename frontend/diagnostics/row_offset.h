#pragma once

#include <vector>

#include <opencv2/core.hpp>

#include "frontend/stereo_matcher.h"

namespace stereovo {

// The vertical offset of a stereo match: v_right - v_left in pixels, measured to a fraction of a
// pixel by Lucas-Kanade (cv::calcOpticalFlowPyrLK) from the left keypoint into the right image,
// started at the descriptor match. In a well-rectified pair it is zero up to noise; a constant
// offset or a trend across the image says the rectification (or calibration) is off.
struct RowOffset {
  float u = 0.0f;  // left pixel
  float v = 0.0f;
  float dy = 0.0f;  // v_right - v_left
};

struct RowOffsetOptions {
  int max_points_per_frame = 150;  // spread over the matches in index order
  int window_px = 21;              // Lucas-Kanade window
  // Tracks that end further than this from the descriptor match (in u) or the row (in v) are
  // dropped as failures.
  double max_disagreement_px = 1.5;
  // Throws InputError naming the field.
  void Validate() const;
};

// Measures up to max_points_per_frame matches of `features` (images rectified, 8-bit gray).
// `right_cx_offset` (StereoCamera::right_cx_offset): the matches' u_right are as if the right
// principal point were the left one's, the right image's columns lie that much further right.
// Deterministic. Throws InputError when the options are invalid.
std::vector<RowOffset> MeasureRowOffsets(const cv::Mat& left, const cv::Mat& right,
                                         const StereoFeatures& features, double right_cx_offset,
                                         const RowOffsetOptions& options = {});

// Robust statistics of the offsets of a run.
struct RowOffsetStats {
  int frames = 0;
  int samples = 0;
  double median_px = 0.0;      // signed
  double median_abs_px = 0.0;  // median |dy|
  double mad_px = 0.0;         // median |dy - median|
  // Least-squares trend dy = a + b (u - cx) + c (v - cy): the offset's change in pixels per
  // 100 px across (b) and down (c) the image. A rotation error between the cameras about the
  // optical axis shows as b, one about the x axis as a constant, a focal-length mismatch as c.
  double slope_u_per_100px = 0.0;
  double slope_v_per_100px = 0.0;
};
RowOffsetStats SummarizeRowOffsets(const std::vector<RowOffset>& offsets, int frames, double cx,
                                   double cy);

}  // namespace stereovo
