#include "core/procedural_texture.h"

#include <algorithm>
#include <cmath>

namespace stereovo {

float ValueNoise1(double x, uint32_t seed) {
  const double fx = FastFloor(x);
  const int64_t ix = static_cast<int64_t>(fx);
  const float t = static_cast<float>(x - fx);
  const float s = t * t * (3.0f - 2.0f * t);
  const float a = LatticeValue01(ix, 0x51ed27, seed);
  const float b = LatticeValue01(ix + 1, 0x51ed27, seed);
  return 2.0f * (a + (b - a) * s) - 1.0f;
}

namespace {
double PulseIntegral(double x, double period, double on) {
  const double k = FastFloor(x / period);
  const double r = x - k * period;
  return k * on + std::min(r, on);
}
}  // namespace

float FilteredPulse(double x, double period, double duty, double width) {
  if (width > 8.0 * period) return static_cast<float>(duty);
  width = std::max(width, 1e-6 * period);
  const double on = duty * period;
  return static_cast<float>(
      (PulseIntegral(x + 0.5 * width, period, on) - PulseIntegral(x - 0.5 * width, period, on)) /
      width);
}

float FilteredBox(double x, double a, double b, double width) {
  width = std::max(width, 1e-9);
  const double lo = std::max(a, x - 0.5 * width);
  const double hi = std::min(b, x + 0.5 * width);
  return hi > lo ? static_cast<float>((hi - lo) / width) : 0.0f;
}

float DetailWeight(double cell_size, double footprint) {
  const double r = cell_size / std::max(footprint, 1e-9);  // pixels per cell
  if (r >= 4.0) return 1.0f;
  if (r <= 1.0) return 0.0f;
  return static_cast<float>((r - 1.0) / 3.0);
}

}  // namespace stereovo
