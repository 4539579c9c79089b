#pragma once

#include <string>

#include "core/io/stereo_rig.h"
#include "core/io/stereo_sequence.h"

namespace stereovo {

// The EuRoC MAV / ASL layout: DIR/mav0/ (or DIR itself) with cam0/ and cam1/, each holding
// sensor.yaml (T_BS, rate_hz, resolution, camera_model pinhole, intrinsics [fu fv cu cv],
// distortion_model radial-tangential or equidistant, distortion_coefficients), data.csv
// ("timestamp_ns,filename" rows, '#' header) and data/ with the images. The pairs are the
// timestamps both cameras have (hardware-triggered: equal to the nanosecond); the images are
// raw and rectified on load. Throws InputError naming the file and key: a missing or malformed
// sensor.yaml key, an unknown camera or distortion model, a data.csv row whose image is missing
// or an image no row names, cameras with different resolutions or rates.
StereoSequence OpenEurocSequence(const std::string& dir);

// True when `dir` has mav0/cam0 or cam0/sensor.yaml.
bool IsEurocLayout(const std::string& dir);

// One camera's sensor.yaml; T_BS (cam to body) goes to *T_body_cam.
CameraCalibration ReadEurocSensorYaml(const std::string& path, Pose* T_body_cam);

}  // namespace stereovo
