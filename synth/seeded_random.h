#pragma once

#include <cstdint>
#include <random>

namespace stereovo {

// Uniform numbers from an explicit engine, independent of the standard library's distributions
// (whose output differs between implementations): the synthetic worlds are the same on every
// machine for a given seed.
class SeededRandom {
 public:
  explicit SeededRandom(uint64_t seed) : engine_(seed) {}
  double Uniform(double a, double b) {
    return a + (b - a) * static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);
  }
  bool Chance(double p) { return Uniform(0.0, 1.0) < p; }
  uint32_t Seed() { return static_cast<uint32_t>(engine_() >> 32); }

 private:
  std::mt19937_64 engine_;
};

}  // namespace stereovo
