#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace stereovo {

// Deterministic, stateless procedural texture primitives. Every function is a pure function of
// its arguments (no global state), so a texture evaluated in world coordinates gives the same
// value for the same surface point whichever camera, thread or frame asks.

// 32-bit integer avalanche hash (lowbias32).
inline uint32_t HashU32(uint32_t x) {
  x ^= x >> 16;
  x *= 0x7feb352dU;
  x ^= x >> 15;
  x *= 0x846ca68bU;
  x ^= x >> 16;
  return x;
}

// 64-bit mixing (splitmix64 finaliser) of a combination of two words.
inline uint64_t HashU64(uint64_t a, uint64_t b) {
  uint64_t z = a * 0x9e3779b97f4a7c15ULL + b + 0x632be59bd9b4e019ULL;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

// floor(x) for finite |x| < 2^62, bit-identical to std::floor there but cheaper without SSE4.1
// (no rounding instruction in baseline x86-64, where std::floor expands to a long sequence).
inline double FastFloor(double x) {
  const double t = static_cast<double>(static_cast<int64_t>(x));  // truncation towards zero
  return t > x ? t - 1.0 : t;
}

// Hash of an integer lattice point to [0, 1].
inline float LatticeValue01(int64_t ix, int64_t iy, uint32_t seed) {
  const uint32_t h = HashU32((static_cast<uint32_t>(ix) * 0x8da6b343U) ^
                             (static_cast<uint32_t>(iy) * 0xd8163841U) ^ seed);
  return static_cast<float>(h >> 8) * (1.0f / 16777215.0f);
}

// Smooth 2D value noise in [-1, 1] with unit wavelength.
inline float ValueNoise2(double x, double y, uint32_t seed) {
  const double fx = FastFloor(x);
  const double fy = FastFloor(y);
  const uint32_t ix = static_cast<uint32_t>(static_cast<int64_t>(fx));
  const uint32_t iy = static_cast<uint32_t>(static_cast<int64_t>(fy));
  const uint32_t ax = ix * 0x8da6b343U;
  const uint32_t bx = ax + 0x8da6b343U;
  const uint32_t ay = (iy * 0xd8163841U) ^ seed;
  const uint32_t by = ((iy + 1U) * 0xd8163841U) ^ seed;
  const float tx = static_cast<float>(x - fx);
  const float ty = static_cast<float>(y - fy);
  const float sx = tx * tx * (3.0f - 2.0f * tx);
  const float sy = ty * ty * (3.0f - 2.0f * ty);
  constexpr float kScale = 1.0f / 16777215.0f;
  const float v00 = static_cast<float>(HashU32(ax ^ ay) >> 8) * kScale;
  const float v10 = static_cast<float>(HashU32(bx ^ ay) >> 8) * kScale;
  const float v01 = static_cast<float>(HashU32(ax ^ by) >> 8) * kScale;
  const float v11 = static_cast<float>(HashU32(bx ^ by) >> 8) * kScale;
  const float a = v00 + (v10 - v00) * sx;
  const float b = v01 + (v11 - v01) * sx;
  return 2.0f * (a + (b - a) * sy) - 1.0f;
}

// Smooth 1D value noise in [-1, 1] with unit wavelength.
float ValueNoise1(double x, uint32_t seed);

// The octave loop of FilteredFbmScalar below, from the lattice coordinates px, py and the
// ratio = wavelength / (2 footprints) of the first octave.
inline float FilteredFbmLatticeScalar(double px, double py, double ratio, int max_octaves,
                                      float gain, uint32_t seed) {
  float sum = 0.0f;
  float amplitude = 1.0f;
  // Octaves with ratio <= 1 are dropped, those between 1 and 2 faded in linearly.
  for (int i = 0; i < max_octaves && ratio > 1.0; ++i) {
    const float weight = ratio >= 2.0 ? 1.0f : static_cast<float>(ratio - 1.0);
    sum += amplitude * weight * ValueNoise2(px + 17.31 * i, py - 7.97 * i, seed + 101U * i);
    // Next octave: twice the frequency, lattice rotated by about 37 degrees to hide its axes.
    const double qx = 1.6 * px - 1.2 * py;
    py = 1.2 * px + 1.6 * py;
    px = qx;
    amplitude *= gain;
    ratio *= 0.5;
  }
  return sum;
}

// Band-limited fractal noise: octaves of ValueNoise2 starting at `base_wavelength` (metres or
// whatever unit x, y use), each half the wavelength of the previous one and `gain` times its
// amplitude. Octaves whose wavelength is below two pixel footprints are dropped (faded out
// between four and two footprints), so the texture does not alias at distance. Returns roughly
// [-1.5, 1.5]; 0 on average.
inline float FilteredFbmScalar(double x, double y, double footprint, double base_wavelength,
                               int max_octaves, float gain, uint32_t seed) {
  const double f = 1.0 / base_wavelength;
  return FilteredFbmLatticeScalar(x * f, y * f, base_wavelength / (2.0 * std::max(footprint, 1e-9)),
                                  max_octaves, gain, seed);
}

// FilteredFbmLatticeScalar, bit for bit; with AVX2 (checked at run time) the noise of four or
// eight octaves is evaluated at once in vector lanes with the same operations on every value
// and the sum taken in the same order.
float FilteredFbmLattice(double px, double py, double ratio, int max_octaves, float gain,
                         uint32_t seed);

// FilteredFbmScalar, bit for bit (the same lattice coordinates and ratio, then
// FilteredFbmLattice).
inline float FilteredFbm(double x, double y, double footprint, double base_wavelength,
                         int max_octaves, float gain, uint32_t seed) {
  const double f = 1.0 / base_wavelength;  // folds to a constant for a constant wavelength
  return FilteredFbmLattice(x * f, y * f, base_wavelength / (2.0 * std::max(footprint, 1e-9)),
                            max_octaves, gain, seed);
}

// Whether FilteredFbmLattice uses its AVX2 path on this machine.
bool FilteredFbmUsesAvx2();

// Integral of the pulse train over (-inf, x], up to a constant (for FilteredPulse).
inline double PulseIntegral(double x, double period, double on) {
  const double k = FastFloor(x / period);
  const double r = x - k * period;
  return k * on + std::min(r, on);
}

// Box-filtered pulse train: the fraction of [x - width/2, x + width/2] covered by the pulses
// [k * period, k * period + duty * period). Exact for any width; tends to `duty` when the
// filter is wide, so periodic patterns fade to their mean instead of aliasing.
inline float FilteredPulse(double x, double period, double duty, double width) {
  if (width > 8.0 * period) return static_cast<float>(duty);
  width = std::max(width, 1e-6 * period);
  const double on = duty * period;
  return static_cast<float>(
      (PulseIntegral(x + 0.5 * width, period, on) - PulseIntegral(x - 0.5 * width, period, on)) /
      width);
}

// Fraction of [x - width/2, x + width/2] inside [a, b].
inline float FilteredBox(double x, double a, double b, double width) {
  width = std::max(width, 1e-9);
  const double lo = std::max(a, x - 0.5 * width);
  const double hi = std::min(b, x + 0.5 * width);
  return hi > lo ? static_cast<float>((hi - lo) / width) : 0.0f;
}

// Smoothstep-like weight that fades per-cell random variation of a pattern with the given cell
// size as the footprint approaches it: 1 when the cells are well resolved, 0 when not.
inline float DetailWeight(double cell_size, double footprint) {
  const double r = cell_size / std::max(footprint, 1e-9);  // pixels per cell
  if (r >= 4.0) return 1.0f;
  if (r <= 1.0) return 0.0f;
  return static_cast<float>((r - 1.0) / 3.0);
}

}  // namespace stereovo
