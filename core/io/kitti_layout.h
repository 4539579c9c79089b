#pragma once

#include <string>
#include <vector>

#include "core/io/stereo_sequence.h"

namespace stereovo {

// A KITTI odometry sequence folder: image_0/ (left), image_1/ (right), calib.txt and an optional
// times.txt. A camera folder holds NNNNNN.png, .jpg, .jpeg, .pgm or .ppm files (the extension in
// any case, one extension per folder; the two folders may differ), read by ReadGrayImage; other
// files are ignored. The images are rectified already. Checks the layout (both folders, one
// extension each, equal counts, contiguous numbering from 0, the calibration, the times and the
// size of the first pair); throws InputError naming the offending file or folder.
StereoSequence OpenKittiSequence(const std::string& dir);

// True when `dir` looks like a KITTI sequence (it has image_0/, image_1/ or calib.txt).
bool IsKittiLayout(const std::string& dir);

}  // namespace stereovo
