#pragma once

#include <string>

#include "core/io/trajectory_io.h"

namespace stereovo {

// The EuRoC / ASL ground truth, mav0/state_groundtruth_estimate0/data.csv: a header line
// starting with '#', then one comma-separated row per state (spaces around the commas allowed):
// timestamp [ns], p_RS_R x y z [m], q_RS w x y z, and optionally the 9 columns of velocity and
// gyroscope and accelerometer biases, which are checked to be numbers and ignored. Note the
// quaternion order w, x, y, z (TUM files write x, y, z, w). Fills timestamps_ns exactly,
// timestamps (seconds) and poses (T_R_S: the body S in the world R). Lines starting with '#' are
// comments anywhere. Throws InputError naming the file and line of a malformed row.
Trajectory ReadEurocGroundTruth(const std::string& path);

// Where a ground truth given as `path` is: `path` itself unless it is a folder, else the first
// of FOLDER/mav0/state_groundtruth_estimate0/data.csv and FOLDER/state_groundtruth_estimate0/
// data.csv that exists (the folder of a EuRoC sequence, or its mav0). Throws InputError naming
// the folder when it holds neither.
std::string ResolveGroundTruthPath(const std::string& path);

}  // namespace stereovo
