#include <cstdio>

#include "apps/commands.h"

namespace stereovo {

int BenchmarkCommand(int, char**) {
  std::fprintf(stderr, "stereovo benchmark: not yet available\n");
  return kExitBadInput;
}

}  // namespace stereovo
