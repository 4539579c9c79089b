#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "core/geometry/se3.h"
#include "synth/radtan_camera.h"
#include "synth/sequence_writer.h"

namespace stereovo {

// The EuRoC/ASL layout of a synthetic sequence (options.format == kEuroc), as EuRoC's MAV
// datasets are distributed, without the IMU and Vicon/Leica folders:
//   ROOT/NAME/mav0/body.yaml
//   ROOT/NAME/mav0/cam0/{sensor.yaml, data.csv, data/<t>.png ...}, cam1 likewise
//   ROOT/NAME/mav0/state_groundtruth_estimate0/{sensor.yaml, data.csv}
// t are integer nanoseconds from kEurocFirstTimestampNs, 1 / rig.rate_hz apart. The ground
// truth is the pose of the body B (T_RS: p_RS_R, q_RS) in a world R with z up (EuRoC's
// convention): R = (x, z, -y) of the synthetic world (x right, y down, z forward), so that
// T_R_B = T_R_W * T_W_cam0 * T_BS(cam0)^-1; velocities are central differences of p_RS_R,
// biases zero. `progress(done, total)` is called after each frame. Throws InputError.
SyntheticSequenceInfo WriteSyntheticEurocSequence(
    const std::string& root, const SyntheticSequenceOptions& options,
    const std::function<void(int, int)>& progress = nullptr);

// The first timestamp of EuRoC's V1_01_easy cam0, an epoch-like value in nanoseconds.
constexpr int64_t kEurocFirstTimestampNs = 1403715273262142976;

// T_R_W: the ground truth's z-up world from the synthetic world.
Pose EurocWorldFromSynthetic();

// Timestamps of `frames` frames at `rate_hz`, from kEurocFirstTimestampNs.
std::vector<int64_t> EurocTimestamps(int frames, double rate_hz);

// A camera's sensor.yaml in EuRoC's format ("%YAML:1.0", T_BS with cols, rows and data,
// rate_hz, resolution, camera_model pinhole, intrinsics [fu, fv, cu, cv], distortion_model
// radial-tangential, distortion_coefficients [k1, k2, p1, p2]); numbers in the shortest form
// that reads back as the same double.
std::string FormatEurocCameraYaml(const RadtanCamera& camera, const Pose& T_BS, double rate_hz,
                                  const std::string& comment);
// A camera's data.csv: "#timestamp [ns],filename" and "<t>,<t>.png" rows.
std::string FormatEurocImageList(const std::vector<int64_t>& timestamps_ns);
// state_groundtruth_estimate0/data.csv from the body poses T_R_B at the timestamps.
std::string FormatEurocGroundTruth(const std::vector<int64_t>& timestamps_ns,
                                   const std::vector<Pose>& T_R_B);

}  // namespace stereovo
