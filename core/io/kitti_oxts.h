#pragma once

#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "core/io/trajectory_io.h"

namespace stereovo {

// The pose part of one OXTS packet of a KITTI raw drive (oxts/data/NNNNNNNNNN.txt: 30 numbers,
// of which the first six: latitude and longitude in degrees, altitude in metres, roll, pitch
// and yaw in radians).
struct OxtsPacket {
  double lat_deg = 0.0, lon_deg = 0.0, alt_m = 0.0;
  double roll = 0.0, pitch = 0.0, yaw = 0.0;
};

// Reads one packet file; throws InputError naming the file (and line) unless it holds 30
// numbers.
OxtsPacket ReadOxtsPacket(const std::string& path);

// The poses of the IMU in the first packet's IMU frame, as the raw devkit's convertOxtsToPose:
// a Mercator projection with the scale of the first latitude (earth radius 6378137 m), the
// rotation Rz(yaw) Ry(pitch) Rx(roll), every pose then taken relative to the first.
std::vector<Pose> OxtsToImuPoses(const std::vector<OxtsPacket>& packets);

// T_cam_imu of a KITTI raw day: R_rect_00 * T_cam_velo * T_velo_imu, from the day folder's
// calib_cam_to_cam.txt, calib_velo_to_cam.txt and calib_imu_to_velo.txt (maps IMU coordinates
// into the rectified camera 00's). Throws InputError naming the file and line.
Pose KittiCamFromImu(const std::string& day_dir);

// A drive's OXTS ground truth as poses of the rectified left camera (00) relative to the first
// packet's, T_cam_imu T_imu0_imui T_cam_imu^-1, with the packets' times (oxts/timestamps.txt,
// exact nanoseconds) for association by time. `oxts_dir` is DRIVE/oxts (or DRIVE holding it);
// the calibration comes from the day folder above the drive.
Trajectory ReadKittiOxtsGroundTruth(const std::string& oxts_dir);

// True when `path` is a folder with data/ and timestamps.txt of OXTS packets, or a drive folder
// holding oxts/.
bool IsKittiOxtsFolder(const std::string& path);

}  // namespace stereovo
