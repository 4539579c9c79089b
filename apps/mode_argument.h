#pragma once

#include <optional>
#include <string>

#include "backend/odometry_options.h"

namespace stereovo {

// The mode a command runs the odometry in, and with it the batch refinement, which runs only in
// ba. `options` holds the configuration of `config_path` (its odometry.mode and odometry.refine).
// Sets options->mode to `mode` (nullopt: the configuration's) and decides options->refine:
// - --refine (`refine_flag`) turns it on, and with a mode other than ba is an error;
// - the configuration's odometry.refine is kept in ba; with pnp chosen by the command (--mode
//   pnp, or demo's pnp run) it is not applied, with a one-line note on stderr unless `quiet`;
// - a configuration that sets odometry.refine with odometry.mode pnp is an error.
// The loop closer (loops.enable) runs in the refinement: it goes with refine when pnp drops it,
// and in ba without the refinement it is an error.
// Throws InputError naming the flag or the file and keys.
void SelectOdometryMode(std::optional<OdometryMode> mode, bool refine_flag,
                        const std::string& config_path, bool quiet, OdometryOptions* options);

}  // namespace stereovo
