#pragma once

#include <string>

#include "synth/options.h"

namespace stereovo {

// The binding of SyntheticSequenceOptions to YAML configuration files (`stereovo synth
// --config FILE`): reads the synth.* keys (synth.scene, synth.width, synth.fx, synth.baseline,
// synth.noise_sigma, synth.moving_objects, synth.lanes, synth.flight_speed, ...) of the file over
// `defaults` (which hold the format) and validates them: a key of the other format's camera,
// path or world is an error, and so is any other key. Throws InputError naming the key (and the
// file, for a missing file, bad YAML, a wrong type or an unknown key).
SyntheticSequenceOptions LoadSyntheticOptions(const std::string& path,
                                              const SyntheticSequenceOptions& defaults = {});

}  // namespace stereovo
