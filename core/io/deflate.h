#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace stereovo {

// Appends the zlib stream (RFC 1950) of data[0, size) to *out. Level 0 stores the data
// (stored blocks of up to 65535 bytes). Levels 1-9 all do the same: the input cut into blocks of
// kDeflateBlockBytes; in each, one greedy scan takes every run of 3 or more bytes equal to the
// byte before them (at a block's start, the previous block's last byte) as matches of distance
// 1, lengths 3-258, like zlib's Z_RLE; there is no other string matching (rendered texture and
// sensor noise leave it little to find). Each block is coded in the smallest of: a Huffman code
// fitted to its token frequencies (length-limited to 15 bits, the code length code to 7) or the
// fixed code, each either with those matches or with literals only, or stored. So a block never
// comes out bigger than without the runs (then it is the same), only smaller: white plot
// backgrounds (long runs of zero bytes once filtered) shrink, noisy camera images do not.
// Deterministic. Throws std::invalid_argument for a level outside [0, 9].
void ZlibCompress(const uint8_t* data, size_t size, int level, std::string* out);

constexpr size_t kDeflateBlockBytes = 1u << 16;

// Code lengths of a Huffman code for freq[0, n) no longer than max_bits (n <= 288,
// max_bits <= 15, n <= 2^max_bits): symbols with frequency 0 get length 0, more frequent
// symbols never get longer codes than less frequent ones, and the code is complete whenever at
// least one frequency is non-zero (a lone used symbol gets length 1, as does one more symbol).
// Exposed for the tests.
void HuffmanCodeLengths(const uint32_t* freq, int n, int max_bits, uint8_t* lengths);

}  // namespace stereovo
