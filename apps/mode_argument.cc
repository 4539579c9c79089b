#include "apps/mode_argument.h"

#include <cstdio>

#include "core/util/error.h"

namespace stereovo {

namespace {

// Decides options->refine (SelectOdometryMode).
void SelectRefinement(std::optional<OdometryMode> mode, bool refine_flag,
                      const std::string& config_path, bool quiet, OdometryOptions* options) {
  const OdometryMode configured = options->mode;
  options->mode = mode.value_or(configured);
  if (refine_flag) {
    if (options->mode != OdometryMode::kBa) {
      throw InputError(mode ? std::string("--refine needs --mode ba")
                            : "--refine needs --mode ba (" + config_path + " sets odometry.mode " +
                                  ToName(configured) + ")");
    }
    options->refine = true;
    return;
  }
  if (!options->refine || options->mode == OdometryMode::kBa) return;
  if (!mode) {
    throw InputError(config_path +
                     ": odometry.refine: true needs odometry.mode ba, the file sets " +
                     ToName(configured));
  }
  options->refine = false;
  options->loops.enable = false;
  if (!quiet) {
    std::fprintf(stderr,
                 "note: odometry.refine of %s is not applied in mode %s (the batch refinement "
                 "runs in ba only)\n",
                 config_path.c_str(), ToName(options->mode));
  }
}

}  // namespace

void SelectOdometryMode(std::optional<OdometryMode> mode, bool refine_flag,
                        const std::string& config_path, bool quiet, OdometryOptions* options) {
  const bool loops_configured = options->loops.enable;
  SelectRefinement(mode, refine_flag, config_path, quiet, options);
  if (loops_configured && options->mode == OdometryMode::kBa && !options->refine) {
    throw InputError(config_path +
                     ": loops.enable: true needs the offline refinement (odometry.refine: true "
                     "or --refine)");
  }
}

}  // namespace stereovo
