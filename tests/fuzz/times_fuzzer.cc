// libFuzzer target for ReadTimesFile (times.txt).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = stereovo::fuzz::WriteInput("times", ".txt", data, size);
  try {
    const std::vector<double> times = stereovo::ReadTimesFile(path);
    // Accepted times are non-empty, finite and non-decreasing.
    if (times.empty()) __builtin_trap();
    for (size_t i = 0; i < times.size(); ++i) {
      if (!std::isfinite(times[i]) || (i > 0 && times[i] < times[i - 1])) __builtin_trap();
    }
  } catch (const stereovo::InputError&) {
  }
  return 0;
}
