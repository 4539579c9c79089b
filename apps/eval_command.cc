#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int EvalCommand(int, char**) {
  std::fprintf(stderr, "stereovo eval: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
