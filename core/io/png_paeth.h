#pragma once

#include <cstdint>

namespace stereovo {

// PNG's Paeth predictor of a pixel byte from its left (a), upper (b) and upper-left (c)
// neighbours: whichever of a, b, c is closest to a + b - c, ties going to a, then b. Written
// with the threshold form (as in stb_image), which compiles to conditional moves: on noisy
// images the textbook comparisons mispredict about every other byte.
inline uint8_t PaethPredictor(int a, int b, int c) {
  const int thresh = 3 * c - (a + b);
  const int lo = a < b ? a : b;
  const int hi = a < b ? b : a;
  const int t0 = hi <= thresh ? lo : c;
  return static_cast<uint8_t>(thresh <= lo ? hi : t0);
}

}  // namespace stereovo
