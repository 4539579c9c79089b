#pragma once

#include <string>
#include <utility>
#include <vector>

#include "synth/options.h"

namespace stereovo {

// The binding of SyntheticSequenceOptions to YAML configuration files (`stereovo synth
// --config FILE`): the one place that knows the synth.* keys and the option field each one sets
// (configs/synth.yaml lists the same keys with their defaults). The option structs stay plain,
// with defaults and a Validate() that names a bad field by its address (OptionError).

// Reads the synth.* keys of the file over `defaults` (which hold the format) and validates them:
// a key of the other format's camera, path or world is an error, and so is any other key.
// Throws InputError naming the key (and the file, for a missing file, bad YAML, a wrong type or
// an unknown key).
SyntheticSequenceOptions LoadSyntheticOptions(const std::string& path,
                                              const SyntheticSequenceOptions& defaults = {});

// options.Validate(), its OptionError rethrown as InputError "config key 'synth.x': ..." naming
// the key of the bad field; for options set from the command line as well as from a file.
void ValidateSyntheticOptions(const SyntheticSequenceOptions& options);

// The synth.* key of a field of `options` ("synth.scene" for &options.scene); empty for a field
// that no key sets.
std::string SyntheticKey(const SyntheticSequenceOptions& options, const void* field);

// Every synth.* key, in reading order, with the value `options` holds for it as a configuration
// file would write it ("synth.scene" -> "street", "synth.width" -> "1241").
std::vector<std::pair<std::string, std::string>> SyntheticConfigValues(
    const SyntheticSequenceOptions& options);

}  // namespace stereovo
