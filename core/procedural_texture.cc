#include "core/procedural_texture.h"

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

}  // namespace stereovo
