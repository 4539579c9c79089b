#pragma once

#include <cstddef>
#include <cstdint>

namespace stereovo {

// CRC-32 of the PNG and zlib formats (reflected polynomial 0xEDB88320, initial and final XOR
// 0xFFFFFFFF). `crc` is the value of the bytes before `data`, so a long input may be fed in
// pieces: Crc32(b, n2, Crc32(a, n1)) == Crc32 of a followed by b. Crc32("123456789") is
// 0xCBF43926.
uint32_t Crc32(const uint8_t* data, size_t size, uint32_t crc = 0);

// Adler-32 of zlib (RFC 1950), chained the same way from `adler` (1 for an empty input).
// Adler32("Wikipedia") is 0x11E60398.
uint32_t Adler32(const uint8_t* data, size_t size, uint32_t adler = 1);

}  // namespace stereovo
