#pragma once

#include <string>

#include "core/io/stereo_rig.h"
#include "core/io/stereo_sequence.h"

namespace stereovo {

// A Kalibr camchain.yaml of a stereo pair: cam0 and cam1, each with camera_model (pinhole),
// intrinsics [fu fv pu pv], distortion_model (radtan, equidistant or none), distortion_coeffs
// and resolution [w h]; cam1's T_cn_cnm1 maps cam0 coordinates into cam1's. An optional
// T_cam_imu of cam0 gives the body (IMU) frame. Throws InputError naming the file and key.
StereoRig ReadKalibrCamchain(const std::string& path);

// A user's raw rig: DIR/left/ and DIR/right/ with one image per frame each (paired in name
// order; the counts must be equal), an optional DIR/times.txt (one time in seconds a line;
// without it 0.1 s steps are assumed), calibrated by a Kalibr camchain (`camchain`; empty:
// DIR/camchain.yaml). The images are rectified on load.
StereoSequence OpenRigSequence(const std::string& dir, const std::string& camchain);

// True when `dir` has left/ and right/ folders.
bool IsRigLayout(const std::string& dir);

}  // namespace stereovo
