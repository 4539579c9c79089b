#pragma once

#include <string>

#include "core/util/error.h"
#include "synth/synthetic_config.h"
#include "test_support.h"

namespace stereovo::test {

// The InputError message LoadSyntheticOptions gives for a configuration whose synth: section is
// `yaml`, loaded over the defaults of `format`; empty when it loads.
inline std::string SyntheticConfigError(const std::string& yaml,
                                        SyntheticFormat format = SyntheticFormat::kKitti) {
  TempDir dir;
  WriteTextFile(dir / "c.yaml", "%YAML:1.0\nsynth:\n" + yaml);
  SyntheticSequenceOptions defaults;
  defaults.format = format;
  try {
    LoadSyntheticOptions(dir / "c.yaml", defaults);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The InputError message ValidateSyntheticOptions gives for `options`; empty when they are valid.
inline std::string SyntheticOptionsError(const SyntheticSequenceOptions& options) {
  try {
    ValidateSyntheticOptions(options);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// The field named by the OptionError that `f` throws; nullptr when it throws none.
template <typename F>
const void* OptionErrorField(F&& f) {
  try {
    f();
  } catch (const OptionError& e) {
    return e.field();
  }
  return nullptr;
}

}  // namespace stereovo::test
