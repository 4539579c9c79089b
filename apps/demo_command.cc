#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int DemoCommand(int, char**) {
  std::fprintf(stderr, "stereovo demo: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
