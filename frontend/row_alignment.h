#pragma once

#include <opencv2/core.hpp>

namespace stereovo {

// Sub-pixel stereo refinement by continuous alignment along the rectified row: Gauss-Newton
// (inverse compositional) on the sum of squared differences of the mean-removed (2r+1)^2
// patches, the left one at its pixel and the right one interpolated at the current shift with
// Lanczos-3, whose flat response leaves almost no pull towards any fractional shift.
//
// A parabola through three SAD costs locks sub-pixel disparities towards whole pixels
// ("pixel locking"): up to 0.10 px on an exactly shifted band-limited texture, where this
// leaves 0.003 px; on the anti-aliased synthetic highway the median match reads a 1.3 px cx
// offset as 1.24-1.31 px per frame, this as 1.30 (docs/measurements.md, "Sub-pixel stereo by
// row alignment").
struct RowAlignmentOptions {
  int patch_radius = 3;
  int max_iterations = 10;
  double max_shift_px = 1.0;  // from the start column; beyond it the match is dropped
};

// `u_right` holds the start: the right-image column of the left pixel (u_left, v) (integer
// coordinates of the left patch centre); on success it holds the refined column. Returns false
// (u_right unchanged) when a patch leaves the image, the patches have no horizontal gradient,
// or the alignment moves further than max_shift_px. 8-bit single-channel images.
bool AlignAlongRow(const cv::Mat& left, const cv::Mat& right, int u_left, int v,
                   const RowAlignmentOptions& options, float* u_right);

}  // namespace stereovo
