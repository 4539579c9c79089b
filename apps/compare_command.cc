#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int CompareCommand(int, char**) {
  std::fprintf(stderr, "stereovo compare: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
