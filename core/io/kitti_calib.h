#pragma once

#include <string>

#include "core/geometry/camera.h"

namespace stereovo {

// Reads P0 and P1 from a KITTI calib.txt (lines "P0: 12 numbers", or the first two lines with no
// labels). Throws InputError with file and line on any malformed content.
StereoCamera LoadKittiCalib(const std::string& path);

}  // namespace stereovo
