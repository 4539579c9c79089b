#pragma once

#include <cstdint>

namespace stereovo {

// The golden-ratio increment of splitmix64: added (times a counter) to a seed before mixing.
constexpr uint64_t kSeedIncrement = 0x9E3779B97F4A7C15ULL;

// splitmix64's finalizer: a well-spread 64-bit value from `z`, for per-frame and per-pair RANSAC
// seeds derived from the run's seed.
constexpr uint64_t MixSeed(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

}  // namespace stereovo
