#include "core/io/crc32.h"

#include <array>

namespace stereovo {

namespace {

// Slicing by 8: kTables[k][n] is the CRC of byte n followed by k zero bytes, so eight input
// bytes are folded per step with eight independent look-ups.
using CrcTables = std::array<std::array<uint32_t, 256>, 8>;

CrcTables MakeCrcTables() {
  CrcTables t{};
  for (uint32_t n = 0; n < 256; ++n) {
    uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][n] = c;
  }
  for (uint32_t n = 0; n < 256; ++n) {
    for (int k = 1; k < 8; ++k) t[k][n] = (t[k - 1][n] >> 8) ^ t[0][t[k - 1][n] & 0xFFu];
  }
  return t;
}

const CrcTables& Tables() {
  static const CrcTables tables = MakeCrcTables();
  return tables;
}

}  // namespace

uint32_t Crc32(const uint8_t* b, size_t size, uint32_t crc) {
  const CrcTables& t = Tables();
  crc = ~crc;
  size_t i = 0;
  for (; i + 8 <= size; i += 8) {
    const uint32_t lo = crc ^ (uint32_t{b[i]} | uint32_t{b[i + 1]} << 8 | uint32_t{b[i + 2]} << 16 |
                               uint32_t{b[i + 3]} << 24);
    crc = t[7][lo & 0xFFu] ^ t[6][(lo >> 8) & 0xFFu] ^ t[5][(lo >> 16) & 0xFFu] ^ t[4][lo >> 24] ^
          t[3][b[i + 4]] ^ t[2][b[i + 5]] ^ t[1][b[i + 6]] ^ t[0][b[i + 7]];
  }
  for (; i < size; ++i) crc = t[0][(crc ^ b[i]) & 0xFFu] ^ (crc >> 8);
  return ~crc;
}

uint32_t Adler32(const uint8_t* data, size_t size, uint32_t adler) {
  constexpr uint32_t kBase = 65521;
  // 5552 is the largest n with 255 n (n + 1) / 2 + (n + 1) (kBase - 1) < 2^32: the sums cannot
  // overflow within a chunk of that many bytes, so the modulo is taken once per chunk.
  constexpr size_t kChunk = 5552;
  uint32_t a = adler & 0xFFFFu;
  uint32_t b = adler >> 16;
  while (size > 0) {
    size_t n = size < kChunk ? size : kChunk;
    size -= n;
    for (; n >= 8; n -= 8, data += 8) {
      a += data[0];
      b += a;
      a += data[1];
      b += a;
      a += data[2];
      b += a;
      a += data[3];
      b += a;
      a += data[4];
      b += a;
      a += data[5];
      b += a;
      a += data[6];
      b += a;
      a += data[7];
      b += a;
    }
    for (; n > 0; --n) {
      a += *data++;
      b += a;
    }
    a %= kBase;
    b %= kBase;
  }
  return (b << 16) | a;
}

}  // namespace stereovo
