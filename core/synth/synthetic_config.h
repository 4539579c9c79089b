#pragma once

#include <string>

#include "core/synth/options.h"

namespace stereovo {

// The binding of SyntheticSequenceOptions to YAML configuration files (`stereovo synth
// --config FILE`): reads the synth.* keys (synth.width, synth.fx, synth.baseline,
// synth.noise_sigma, synth.moving_objects, ...) of the file over the defaults and validates
// them; any other key is rejected. Throws InputError naming the key (and the file, for a
// missing file, bad YAML, a wrong type or an unknown key).
SyntheticSequenceOptions LoadSyntheticOptions(const std::string& path);

}  // namespace stereovo
