#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int SynthCommand(int, char**) {
  std::fprintf(stderr, "stereovo synth: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
