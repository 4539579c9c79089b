#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int RunCommand(int, char**) {
  std::fprintf(stderr, "stereovo run: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
