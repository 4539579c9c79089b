#include "synth/procedural_texture.h"

#include <cstdint>
#include <cstring>
#include <random>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

uint32_t Bits(float v) {
  uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

TEST(ProceduralTexture, FilteredFbmIsBitIdenticalToTheScalarLoop) {
  RecordProperty("avx2", FilteredFbmUsesAvx2() ? "yes" : "no");
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int differ = 0;
  for (int k = 0; k < 200000; ++k) {
    // Coordinates from centimetres to far beyond the SSE2 integer range (those take the
    // one-at-a-time path), footprints from none to wider than every octave.
    const double scale = std::pow(10.0, -2.0 + 12.0 * unit(rng));
    const double x = (unit(rng) - 0.5) * scale, y = (unit(rng) - 0.5) * scale;
    const double footprint = k % 10 == 0 ? 0.0 : std::pow(10.0, -5.0 + 6.0 * unit(rng));
    const double wavelength = std::pow(10.0, -1.0 + 2.5 * unit(rng));
    const int octaves = static_cast<int>(rng() % 12);
    const float gain = static_cast<float>(0.3 + 0.7 * unit(rng));
    const uint32_t seed = static_cast<uint32_t>(rng());
    const float a = FilteredFbm(x, y, footprint, wavelength, octaves, gain, seed);
    const float b = FilteredFbmScalar(x, y, footprint, wavelength, octaves, gain, seed);
    if (Bits(a) != Bits(b) && differ++ < 5) {
      ADD_FAILURE() << "x " << x << " y " << y << " footprint " << footprint << " wavelength "
                    << wavelength << " octaves " << octaves << ": " << a << " vs " << b;
    }
  }
  EXPECT_EQ(differ, 0);
  // Lattice points and their neighbours exactly (floors of integers and of just below).
  for (double x : {-3.0, -1.0, -0.0, 0.0, 1.0, 2.0, 1073741823.0, -1073741823.0}) {
    for (double dx : {0.0, -1e-12, 1e-12}) {
      const double p = x + dx * std::max(1.0, std::abs(x));
      EXPECT_EQ(Bits(FilteredFbm(p, -p, 1e-4, 1.0, 9, 0.7f, 3)),
                Bits(FilteredFbmScalar(p, -p, 1e-4, 1.0, 9, 0.7f, 3)))
          << p;
    }
  }
}

TEST(ProceduralTexture, FilteredFbmDropsOctavesBelowTwoFootprints) {
  // Wider than the first octave: nothing left; a fine footprint keeps the noise.
  EXPECT_EQ(FilteredFbm(1.3, 2.7, 10.0, 1.0, 6, 0.5f, 1), 0.0f);
  EXPECT_NE(FilteredFbm(1.3, 2.7, 1e-3, 1.0, 6, 0.5f, 1), 0.0f);
  EXPECT_EQ(FilteredFbm(1.3, 2.7, 1e-3, 1.0, 1, 0.5f, 1), ValueNoise2(1.3, 2.7, 1));
}

}  // namespace
}  // namespace stereovo
