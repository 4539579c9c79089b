#include "synth/procedural_texture.h"

#include <cstring>

#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
#define STEREOVO_FBM_AVX2 1
#endif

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

#if defined(STEREOVO_FBM_AVX2)

namespace {

// HashU32 of every lane.
__attribute__((target("avx2"))) inline __m256i HashU32x8(__m256i x) {
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(0x7feb352d));
  x = _mm256_xor_si256(x, _mm256_srli_epi32(x, 15));
  x = _mm256_mullo_epi32(x, _mm256_set1_epi32(static_cast<int>(0x846ca68bU)));
  return _mm256_xor_si256(x, _mm256_srli_epi32(x, 16));
}

// ValueNoise2 of eight points (lanes 0-3 in x0, y0, 4-7 in x1, y1; |x|, |y| < 2^30): the same
// operations lane by lane, so the same floats. floor equals FastFloor there, and the integer
// lanes hold the low 32 bits that ValueNoise2 hashes.
__attribute__((target("avx2"))) inline __m256 ValueNoise2x8(__m256d x0, __m256d x1, __m256d y0,
                                                            __m256d y1, __m256i seeds) {
  const __m256d fx0 = _mm256_floor_pd(x0), fx1 = _mm256_floor_pd(x1);
  const __m256d fy0 = _mm256_floor_pd(y0), fy1 = _mm256_floor_pd(y1);
  const __m256i ix = _mm256_set_m128i(_mm256_cvttpd_epi32(fx1), _mm256_cvttpd_epi32(fx0));
  const __m256i iy = _mm256_set_m128i(_mm256_cvttpd_epi32(fy1), _mm256_cvttpd_epi32(fy0));
  const __m256i kx = _mm256_set1_epi32(static_cast<int>(0x8da6b343U));
  const __m256i ky = _mm256_set1_epi32(static_cast<int>(0xd8163841U));
  const __m256i ax = _mm256_mullo_epi32(ix, kx);
  const __m256i bx = _mm256_add_epi32(ax, kx);
  const __m256i my = _mm256_mullo_epi32(iy, ky);
  const __m256i ay = _mm256_xor_si256(my, seeds);
  const __m256i by = _mm256_xor_si256(_mm256_add_epi32(my, ky), seeds);
  const __m256 tx = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_sub_pd(x1, fx1)),
                                    _mm256_cvtpd_ps(_mm256_sub_pd(x0, fx0)));
  const __m256 ty = _mm256_set_m128(_mm256_cvtpd_ps(_mm256_sub_pd(y1, fy1)),
                                    _mm256_cvtpd_ps(_mm256_sub_pd(y0, fy0)));
  const __m256 two = _mm256_set1_ps(2.0f), three = _mm256_set1_ps(3.0f);
  const __m256 sx =
      _mm256_mul_ps(_mm256_mul_ps(tx, tx), _mm256_sub_ps(three, _mm256_mul_ps(two, tx)));
  const __m256 sy =
      _mm256_mul_ps(_mm256_mul_ps(ty, ty), _mm256_sub_ps(three, _mm256_mul_ps(two, ty)));
  const __m256 scale = _mm256_set1_ps(1.0f / 16777215.0f);
  const __m256 v00 = _mm256_mul_ps(
      _mm256_cvtepi32_ps(_mm256_srli_epi32(HashU32x8(_mm256_xor_si256(ax, ay)), 8)), scale);
  const __m256 v10 = _mm256_mul_ps(
      _mm256_cvtepi32_ps(_mm256_srli_epi32(HashU32x8(_mm256_xor_si256(bx, ay)), 8)), scale);
  const __m256 v01 = _mm256_mul_ps(
      _mm256_cvtepi32_ps(_mm256_srli_epi32(HashU32x8(_mm256_xor_si256(ax, by)), 8)), scale);
  const __m256 v11 = _mm256_mul_ps(
      _mm256_cvtepi32_ps(_mm256_srli_epi32(HashU32x8(_mm256_xor_si256(bx, by)), 8)), scale);
  const __m256 a = _mm256_add_ps(v00, _mm256_mul_ps(_mm256_sub_ps(v10, v00), sx));
  const __m256 b = _mm256_add_ps(v01, _mm256_mul_ps(_mm256_sub_ps(v11, v01), sx));
  return _mm256_sub_ps(_mm256_mul_ps(two, _mm256_add_ps(a, _mm256_mul_ps(_mm256_sub_ps(b, a), sy))),
                       _mm256_set1_ps(1.0f));
}

// HashU32 of every lane.
__attribute__((target("avx2"))) inline __m128i HashU32x4(__m128i x) {
  x = _mm_xor_si128(x, _mm_srli_epi32(x, 16));
  x = _mm_mullo_epi32(x, _mm_set1_epi32(0x7feb352d));
  x = _mm_xor_si128(x, _mm_srli_epi32(x, 15));
  x = _mm_mullo_epi32(x, _mm_set1_epi32(static_cast<int>(0x846ca68bU)));
  return _mm_xor_si128(x, _mm_srli_epi32(x, 16));
}

// ValueNoise2x8 for four points.
__attribute__((target("avx2"))) inline __m128 ValueNoise2x4(__m256d x, __m256d y, __m128i seeds) {
  const __m256d fx = _mm256_floor_pd(x), fy = _mm256_floor_pd(y);
  const __m128i ix = _mm256_cvttpd_epi32(fx), iy = _mm256_cvttpd_epi32(fy);
  const __m128i kx = _mm_set1_epi32(static_cast<int>(0x8da6b343U));
  const __m128i ky = _mm_set1_epi32(static_cast<int>(0xd8163841U));
  const __m128i ax = _mm_mullo_epi32(ix, kx);
  const __m128i bx = _mm_add_epi32(ax, kx);
  const __m128i my = _mm_mullo_epi32(iy, ky);
  const __m128i ay = _mm_xor_si128(my, seeds);
  const __m128i by = _mm_xor_si128(_mm_add_epi32(my, ky), seeds);
  const __m128 tx = _mm256_cvtpd_ps(_mm256_sub_pd(x, fx));
  const __m128 ty = _mm256_cvtpd_ps(_mm256_sub_pd(y, fy));
  const __m128 two = _mm_set1_ps(2.0f), three = _mm_set1_ps(3.0f);
  const __m128 sx = _mm_mul_ps(_mm_mul_ps(tx, tx), _mm_sub_ps(three, _mm_mul_ps(two, tx)));
  const __m128 sy = _mm_mul_ps(_mm_mul_ps(ty, ty), _mm_sub_ps(three, _mm_mul_ps(two, ty)));
  const __m128 scale = _mm_set1_ps(1.0f / 16777215.0f);
  const __m128 v00 =
      _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(HashU32x4(_mm_xor_si128(ax, ay)), 8)), scale);
  const __m128 v10 =
      _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(HashU32x4(_mm_xor_si128(bx, ay)), 8)), scale);
  const __m128 v01 =
      _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(HashU32x4(_mm_xor_si128(ax, by)), 8)), scale);
  const __m128 v11 =
      _mm_mul_ps(_mm_cvtepi32_ps(_mm_srli_epi32(HashU32x4(_mm_xor_si128(bx, by)), 8)), scale);
  const __m128 a = _mm_add_ps(v00, _mm_mul_ps(_mm_sub_ps(v10, v00), sx));
  const __m128 b = _mm_add_ps(v01, _mm_mul_ps(_mm_sub_ps(v11, v01), sx));
  return _mm_sub_ps(_mm_mul_ps(two, _mm_add_ps(a, _mm_mul_ps(_mm_sub_ps(b, a), sy))),
                    _mm_set1_ps(1.0f));
}

// Bit k set when |lane k| < 2^30 (false for NaN).
__attribute__((target("avx2"))) inline int InRange(__m256d v) {
  const __m256d magnitude = _mm256_andnot_pd(_mm256_set1_pd(-0.0), v);
  return _mm256_movemask_pd(_mm256_cmp_pd(magnitude, _mm256_set1_pd(1073741824.0), _CMP_LT_OQ));
}

// Octaves that FilteredFbmLatticeScalar evaluates: the k < max_octaves with ratio / 2^k > 1 (the
// halvings are exact), read off the exponent of ratio.
inline int OctaveCount(double ratio, int max_octaves) {
  if (!(ratio > 1.0)) return 0;
  uint64_t bits;
  std::memcpy(&bits, &ratio, sizeof bits);
  const int exponent = static_cast<int>((bits >> 52) & 0x7ff) - 1023;  // ratio = 1.m * 2^e
  const int count = exponent + ((bits & 0xfffffffffffffULL) != 0 ? 1 : 0);
  return std::min(count, max_octaves);
}

// The inputs of `n` octaves (at most 8) of FilteredFbmLatticeScalar, from octave i0 on: the lattice
// point and seed of each, and amplitude times weight; advances px, py, amplitude and ratio.
template <int kMax>
inline void OctaveInputs(int i0, int n, double* px, double* py, float* amplitude, double* ratio,
                         float gain, double* ox, double* oy, float* w) {
  for (int k = 0; k < kMax; ++k) {
    if (k < n) {
      const int i = i0 + k;
      const float weight = *ratio >= 2.0 ? 1.0f : static_cast<float>(*ratio - 1.0);
      ox[k] = *px + 17.31 * i;
      oy[k] = *py - 7.97 * i;
      w[k] = *amplitude * weight;
      const double qx = 1.6 * *px - 1.2 * *py;
      *py = 1.2 * *px + 1.6 * *py;
      *px = qx;
      *amplitude *= gain;
      *ratio *= 0.5;
    } else {
      ox[k] = oy[k] = 0.0;
      w[k] = 0.0f;
    }
  }
}

// FilteredFbmLatticeScalar with the noise of four or eight octaves at a time (no FMA: the target
// has none, so every product and sum is rounded as in the scalar code).
__attribute__((target("avx2"))) float FilteredFbmLatticeAvx2(double px, double py, double ratio,
                                                             int max_octaves, float gain,
                                                             uint32_t seed) {
  const int octaves = OctaveCount(ratio, max_octaves);
  float sum = 0.0f;
  float amplitude = 1.0f;
  for (int i0 = 0; i0 < octaves;) {
    const int n = std::min(8, octaves - i0);
    double ox[8], oy[8];
    float w[8];
    float term[8];
    if (n <= 4) {
      OctaveInputs<4>(i0, n, &px, &py, &amplitude, &ratio, gain, ox, oy, w);
      const __m256d x0 = _mm256_set_pd(ox[3], ox[2], ox[1], ox[0]);
      const __m256d y0 = _mm256_set_pd(oy[3], oy[2], oy[1], oy[0]);
      const int valid = (1 << n) - 1;
      if ((InRange(x0) & InRange(y0) & valid) != valid) {  // beyond the integer lanes
        for (int k = 0; k < n; ++k)
          term[k] = w[k] * ValueNoise2(ox[k], oy[k], seed + 101U * (i0 + k));
      } else {
        const __m128i seeds = _mm_add_epi32(_mm_set1_epi32(static_cast<int>(seed + 101U * i0)),
                                            _mm_set_epi32(303, 202, 101, 0));
        _mm_storeu_ps(term,
                      _mm_mul_ps(_mm_set_ps(w[3], w[2], w[1], w[0]), ValueNoise2x4(x0, y0, seeds)));
      }
    } else {
      OctaveInputs<8>(i0, n, &px, &py, &amplitude, &ratio, gain, ox, oy, w);
      const __m256d x0 = _mm256_set_pd(ox[3], ox[2], ox[1], ox[0]);
      const __m256d x1 = _mm256_set_pd(ox[7], ox[6], ox[5], ox[4]);
      const __m256d y0 = _mm256_set_pd(oy[3], oy[2], oy[1], oy[0]);
      const __m256d y1 = _mm256_set_pd(oy[7], oy[6], oy[5], oy[4]);
      const int valid = (1 << n) - 1;
      const int ok = (InRange(x0) & InRange(y0)) | ((InRange(x1) & InRange(y1)) << 4);
      if ((ok & valid) != valid) {  // beyond the integer lanes (or not finite): one at a time
        for (int k = 0; k < n; ++k)
          term[k] = w[k] * ValueNoise2(ox[k], oy[k], seed + 101U * (i0 + k));
      } else {
        const __m256i seeds =
            _mm256_add_epi32(_mm256_set1_epi32(static_cast<int>(seed + 101U * i0)),
                             _mm256_set_epi32(707, 606, 505, 404, 303, 202, 101, 0));
        _mm256_storeu_ps(
            term, _mm256_mul_ps(_mm256_set_ps(w[7], w[6], w[5], w[4], w[3], w[2], w[1], w[0]),
                                ValueNoise2x8(x0, x1, y0, y1, seeds)));
      }
    }
    for (int k = 0; k < n; ++k) sum += term[k];
    i0 += n;
  }
  return sum;
}

bool DetectAvx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

const bool kHaveAvx2 = DetectAvx2();

}  // namespace

float FilteredFbmLattice(double px, double py, double ratio, int max_octaves, float gain,
                         uint32_t seed) {
  if (kHaveAvx2) return FilteredFbmLatticeAvx2(px, py, ratio, max_octaves, gain, seed);
  return FilteredFbmLatticeScalar(px, py, ratio, max_octaves, gain, seed);
}

bool FilteredFbmUsesAvx2() { return kHaveAvx2; }

#else

float FilteredFbmLattice(double px, double py, double ratio, int max_octaves, float gain,
                         uint32_t seed) {
  return FilteredFbmLatticeScalar(px, py, ratio, max_octaves, gain, seed);
}

bool FilteredFbmUsesAvx2() { return false; }

#endif

}  // namespace stereovo
