#pragma once

#include <opencv2/core.hpp>

namespace stereovo {

// Sub-pixel stereo refinement by continuous alignment along the rectified row: Gauss-Newton on
// the sum of squared differences of the mean-removed (2r+1)^2 patches, both images interpolated
// linearly at +-s/2 so that the interpolation smooths both patches alike at every shift.
//
// A parabola through three SAD costs locks sub-pixel disparities towards whole pixels
// ("pixel locking"): on the anti-aliased synthetic highway, 1.3 px of cx offset measured as
// -1.2 px at most matches (docs/measurements.md, "Sub-pixel stereo by row alignment").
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
