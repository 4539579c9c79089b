#pragma once

#include <string>

#include "core/io/stereo_sequence.h"

namespace stereovo {

// A KITTI raw drive as downloaded (DATE/DATE_drive_NNNN_sync or _extract): image_00/ (left) and
// image_01/ (right), each with data/ (the images, named by index) and timestamps.txt (one
// "YYYY-MM-DD HH:MM:SS.fffffffff" per image), and the day's calib_cam_to_cam.txt in the drive's
// parent folder (or in the drive folder). The first image's size tells the kind: S_rect_00 (a
// rectified _sync drive, read as it is with the camera of P_rect_00 / P_rect_01) or S_00 (raw,
// unrectified images: undistorted and rectified on load by K, D, R_rect, P_rect of cameras 00
// and 01 into exactly the rectified geometry KITTI publishes, so that _extract and _sync drives
// give comparable poses, of the rectified left camera). Pairs are made by index where both
// cameras have the same number of images at the same times, else by timestamp: images without a
// partner within a quarter of the frame interval are skipped, and the sequence's warnings() say
// which. Timestamps are kept as nanoseconds (TUM output carries them). Throws InputError naming
// the file (and line) for a missing or malformed folder, image, timestamp or calibration.
//
// `color`: the colour pair image_02/ and image_03/ with cameras 02 and 03 (read as gray), its
// poses those of the rectified camera 00 all the same (the pair's P_rect_02 offset undone).
StereoSequence OpenKittiRawSequence(const std::string& dir, bool color = false);

// True when `dir` looks like a KITTI raw drive (it has image_00/data/, image_01/data/,
// image_02/data/ or image_03/data/).
bool IsKittiRawLayout(const std::string& dir);

// True when the drive has the colour pair only (image_02/, image_03/, no image_00/ or
// image_01/): auto detection then reads it.
bool IsKittiRawColorOnly(const std::string& dir);

}  // namespace stereovo
