#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "core/io/stereo_rig.h"

namespace stereovo {

// A KITTI raw day's camera calibration (calib_cam_to_cam.txt) as the rig of two of its cameras
// (00 and 01, the gray pair, by default): each camera's raw intrinsics K_xx, its five distortion
// coefficients D_xx (k1 k2 p1 p2 k3) and size S_xx; their extrinsics from R_xx, T_xx (camera 00
// into camera xx); and the rectification KITTI publishes (R_rect_xx, P_rect_xx into S_rect_xx),
// which rectifies the raw images into exactly the geometry of the dataset's rectified images.
// Throws InputError with file and line on a missing or malformed entry.
StereoRig LoadKittiRawCalib(const std::string& path, int left_camera = 0, int right_camera = 1);

// A KITTI raw timestamp, "YYYY-MM-DD HH:MM:SS.fffffffff" (the date-time strings of
// timestamps.txt; 0 to 9 decimals), as nanoseconds since 1970-01-01 00:00 of the same clock (the
// strings carry no time zone). False when `text` is not one.
bool ParseKittiDateTime(const std::string& text, int64_t* ns);

// The times of a KITTI raw timestamps.txt (one such date-time a line, blank lines skipped,
// increasing) in nanoseconds. Throws InputError naming the file and line.
std::vector<int64_t> ReadKittiDateTimes(const std::string& path);

}  // namespace stereovo
