#pragma once

#include <string>

#include "core/geometry/camera.h"

namespace stereovo {

// Reads P0 and P1 from a KITTI calib.txt (lines "P0: 12 numbers", or the first two lines with no
// labels). fx, fy, cx, cy come from P0, the baseline from P1 (-P1[0][3] / P1[0][0]) and
// right_cx_offset = P1[0][2] - P0[0][2], so that a principal point corrected in P1 (as
// `stereovo calib-check` suggests) takes effect. Throws InputError with file and line on any
// malformed content.
StereoCamera LoadKittiCalib(const std::string& path);

}  // namespace stereovo
