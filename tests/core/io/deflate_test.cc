// ZlibCompress (Huffman codes, matches of distance 1 only) checked by zlib's own decompressor and
// by ZlibInflate, and the length-limited Huffman code construction.
#include "core/io/deflate.h"

#include <zlib.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/inflate.h"
#include "png_test_util.h"

namespace stereovo {
namespace {

using Bytes = std::vector<uint8_t>;

std::string Compress(const Bytes& data, int level) {
  std::string out;
  ZlibCompress(data.data(), data.size(), level, &out);
  return out;
}

void ExpectRoundTrip(const Bytes& data, int level) {
  const std::string z = Compress(data, level);
  // zlib's decoder...
  Bytes by_zlib(data.size() + 1);
  uLongf n = by_zlib.size();
  ASSERT_EQ(uncompress(by_zlib.data(), &n, reinterpret_cast<const Bytef*>(z.data()), z.size()),
            Z_OK)
      << "size " << data.size() << " level " << level;
  by_zlib.resize(n);
  EXPECT_EQ(by_zlib, data);
  // ... and ours.
  Bytes by_us(data.size());
  EXPECT_EQ(
      ZlibInflate(reinterpret_cast<const uint8_t*>(z.data()), z.size(), by_us.data(), by_us.size()),
      "");
  EXPECT_EQ(by_us, data);
}

Bytes Skewed(size_t n, std::mt19937* rng) {
  // Roughly geometric byte values, like filtered image rows.
  std::geometric_distribution<int> g(0.15);
  Bytes b(n);
  for (uint8_t& v : b) {
    const int x = std::min(g(*rng), 127);
    v = static_cast<uint8_t>((*rng)() % 2 ? x : 256 - x);
  }
  return b;
}

// Runs of random lengths (1 + geometric: mean 1 / p), a third of them of zeros, the others of
// random values; with a small p like a filtered plot's long runs.
Bytes RunsOf(size_t n, double p, std::mt19937* rng) {
  std::geometric_distribution<int> length(p);
  Bytes b;
  b.reserve(n);
  while (b.size() < n) {
    const uint8_t v = (*rng)() % 3 == 0 ? 0 : static_cast<uint8_t>((*rng)() % 256);
    b.insert(b.end(), std::min<size_t>(1 + length(*rng), n - b.size()), v);
  }
  return b;
}

// Size of zlib's stream of the data with the given level and strategy.
size_t ZlibSize(const Bytes& data, int level, int strategy) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, level, Z_DEFLATED, 15, 8, strategy), Z_OK);
  Bytes out(deflateBound(&z, data.size()));
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  const size_t size = z.total_out;
  deflateEnd(&z);
  return size;
}

TEST(Deflate, RoundTripsThroughZlibAndInflate) {
  std::mt19937 rng(3);
  for (size_t n : {0u, 1u, 2u, 3u, 100u, 65535u, 65536u, 65537u, 200001u}) {
    const std::string random = test::RandomBytes(n, &rng);
    const std::vector<Bytes> inputs = {
        Bytes(n, 0),     Bytes(n, 0xFF),        Bytes(random.begin(), random.end()),
        Skewed(n, &rng), RunsOf(n, 0.05, &rng), RunsOf(n, 0.5, &rng)};
    for (const Bytes& data : inputs) {
      for (int level = 0; level <= 9; ++level) ExpectRoundTrip(data, level);
    }
  }
}

// A run of k equal bytes between two other ones: its first byte a literal, then a match of
// length k - 1 when that is 3 or more (longer than 258: several matches, the last maybe too short
// and literals).
TEST(Deflate, RunsOfEveryLength) {
  for (size_t k = 1; k <= 1100; ++k) {
    Bytes data = {'x', 'y'};
    data.insert(data.end(), k, 'r');
    data.push_back('z');
    ExpectRoundTrip(data, 1);
    if (k >= 64) {
      // Fixed code: a match of 258 bytes takes 8 + 5 bits, the literals would take 8 each.
      EXPECT_LT(Compress(data, 1).size(), 16 + k / 16) << k;
    }
  }
  // All the lengths in one block, coded dynamically: runs of 1..300 bytes, each a value other
  // than the one before.
  std::mt19937 rng(7);
  Bytes data;
  for (size_t k = 1; k <= 300; ++k) {
    uint8_t v;
    do {
      v = static_cast<uint8_t>(rng() % 8);
    } while (!data.empty() && v == data.back());
    data.insert(data.end(), k, v);
    data.push_back(static_cast<uint8_t>(rng() % 256));  // and a literal or two between
  }
  ASSERT_LT(data.size(), kDeflateBlockBytes);
  ExpectRoundTrip(data, 1);
  EXPECT_LT(Compress(data, 1).size(), data.size() / 20);
}

// The first byte has no byte before it: a literal, even when the input repeats it at once.
TEST(Deflate, RunsAtTheStart) {
  for (size_t n = 1; n <= 300; ++n) {
    for (uint8_t v : {0x00, 0x7F, 0xFF}) ExpectRoundTrip(Bytes(n, v), 1);
    Bytes data(n, 9);
    data.push_back(1);
    data.insert(data.end(), n, 1);
    ExpectRoundTrip(data, 1);
  }
}

// A run may start at a block's first byte, repeating the previous block's last one, and runs
// end at a block's end.
TEST(Deflate, RunsAtBlockBoundaries) {
  std::mt19937 rng(8);
  const Bytes background = RunsOf(3 * kDeflateBlockBytes + 100, 0.1, &rng);
  for (size_t boundary : {kDeflateBlockBytes, 2 * kDeflateBlockBytes}) {
    for (int from : {-600, -300, -259, -258, -257, -10, -4, -3, -2, -1, 0, 1, 2, 3}) {
      for (int to : {-2, -1, 0, 1, 2, 3, 4, 257, 258, 259, 260, 600}) {
        if (to <= from) continue;
        Bytes data = background;
        const uint8_t v = static_cast<uint8_t>(data[boundary + from - 1] + 1);  // a new value
        std::fill(data.begin() + static_cast<std::ptrdiff_t>(boundary) + from,
                  data.begin() + static_cast<std::ptrdiff_t>(boundary) + to, v);
        ExpectRoundTrip(data, 1);
      }
    }
  }
  // All the same bytes: runs straight across every boundary.
  for (size_t n : {kDeflateBlockBytes - 1, kDeflateBlockBytes, kDeflateBlockBytes + 1,
                   kDeflateBlockBytes + 2, kDeflateBlockBytes + 3, 3 * kDeflateBlockBytes + 258}) {
    ExpectRoundTrip(Bytes(n, 0), 1);
  }
}

TEST(Deflate, AllEqualBytesTakeAboutTwoBitsPerMatch) {
  const size_t n = size_t{1} << 20;
  for (int level = 1; level <= 9; ++level) {
    const std::string z = Compress(Bytes(n, 0x55), level);
    // n / 258 matches of symbol 285 and distance code 0, one bit each, plus the block headers.
    EXPECT_LT(z.size(), n / 258 / 4 + 16 * 40) << level;
  }
  ExpectRoundTrip(Bytes(n, 0x55), 1);
}

// Patterns whose runs are too short for a match, or just long enough.
TEST(Deflate, AlternatingPatterns) {
  std::mt19937 rng(9);
  for (const std::string unit : {"ab", "aab", "aabb", "aaab", "aaaab", "aaaabbbb", "abbba"}) {
    for (size_t n : {size_t{1}, size_t{7}, size_t{1000}, size_t{70000}}) {
      Bytes data;
      while (data.size() < n) data.insert(data.end(), unit.begin(), unit.end());
      ExpectRoundTrip(data, 1);
    }
  }
  // Runs of 1-5 bytes of two or three values: matches of lengths 3 and 4 now and then.
  for (int values : {2, 3}) {
    Bytes data;
    while (data.size() < 100000) {
      data.insert(data.end(), 1 + rng() % 5, static_cast<uint8_t>(rng() % values));
    }
    ExpectRoundTrip(data, 1);
  }
}

// Type of the first block (0 stored, 1 fixed, 2 dynamic) and its final flag.
int FirstBlockType(const std::string& z) { return (static_cast<uint8_t>(z[2]) >> 1) & 3; }
bool FirstBlockFinal(const std::string& z) { return (static_cast<uint8_t>(z[2]) & 1) != 0; }

TEST(Deflate, PicksTheSmallestBlockType) {
  std::mt19937 rng(4);
  const std::string random = test::RandomBytes(2000, &rng);
  const Bytes noise(random.begin(), random.end());
  EXPECT_EQ(FirstBlockType(Compress(noise, 1)), 0);  // Huffman coding cannot beat 8 bits a byte
  EXPECT_EQ(FirstBlockType(Compress({'h', 'e', 'l', 'l', 'o'}, 1)), 1);  // too short for a table
  EXPECT_EQ(FirstBlockType(Compress({}, 1)), 1);
  const std::string skewed = Compress(Skewed(100000, &rng), 1);
  EXPECT_EQ(FirstBlockType(skewed), 2);
  EXPECT_FALSE(FirstBlockFinal(skewed));  // 100000 bytes: two blocks
  EXPECT_TRUE(FirstBlockFinal(Compress(Skewed(60000, &rng), 1)));
  // Short runs: the fixed code with matches; long ones pay for a fitted code.
  EXPECT_EQ(FirstBlockType(Compress(Bytes(1000, 0), 1)), 1);
  EXPECT_LT(Compress(Bytes(1000, 0), 1).size(), 2u + 12 + 4);  // 1000 literals: 1000+ bytes
  EXPECT_EQ(FirstBlockType(Compress(Bytes(kDeflateBlockBytes, 0), 1)), 2);
  // Level 0 stores, whatever the data.
  EXPECT_EQ(FirstBlockType(Compress(Bytes(1000, 0), 0)), 0);
  // Levels 1-9 are one algorithm.
  for (const Bytes& data : {Skewed(70000, &rng), RunsOf(70000, 0.1, &rng)}) {
    for (int level = 2; level <= 9; ++level) EXPECT_EQ(Compress(data, level), Compress(data, 1));
  }
}

// Where runs do not pay (noise-like filtered camera images), as small as Huffman coding only.
TEST(Deflate, CompressesLikeZlibHuffmanOnly) {
  std::mt19937 rng(6);
  const Bytes data = Skewed(466000, &rng);
  const double zlib_size = static_cast<double>(ZlibSize(data, 1, Z_HUFFMAN_ONLY));
  const double ours = static_cast<double>(Compress(data, 1).size());
  EXPECT_LT(ours, 1.02 * zlib_size) << ours << " vs " << zlib_size;
}

// Where they do, about as small as zlib's run-length mode (the same matches), and much smaller
// than Huffman coding only. With long runs, few tokens a block, the header of every
// kDeflateBlockBytes costs a few per cent more than zlib's blocks of about 16384 tokens do
// (p = 0.01: 21462 bytes against 20536; 20474 with blocks of 1 MiB).
TEST(Deflate, CompressesLikeZlibRle) {
  std::mt19937 rng(10);
  for (double p : {0.01, 0.1, 0.4}) {
    const Bytes data = RunsOf(1000000, p, &rng);
    const double rle = static_cast<double>(ZlibSize(data, 1, Z_RLE));
    const double ours = static_cast<double>(Compress(data, 1).size());
    EXPECT_LT(ours, (p < 0.05 ? 1.06 : 1.01) * rle) << p << ": " << ours << " vs " << rle;
    EXPECT_LT(ours, 0.75 * static_cast<double>(ZlibSize(data, 1, Z_HUFFMAN_ONLY))) << p;
  }
}

TEST(Deflate, RejectsBadLevels) {
  std::string out;
  EXPECT_THROW(ZlibCompress(nullptr, 0, -1, &out), std::invalid_argument);
  EXPECT_THROW(ZlibCompress(nullptr, 0, 10, &out), std::invalid_argument);
}

// Checks a code: lengths within [1, max_bits] for used symbols, 0 for the others, the Kraft
// sum exactly 1, and a more frequent symbol never with a longer code.
void ExpectGoodCode(const std::vector<uint32_t>& freq, int max_bits) {
  std::vector<uint8_t> len(freq.size());
  HuffmanCodeLengths(freq.data(), static_cast<int>(freq.size()), max_bits, len.data());
  double kraft = 0.0;
  for (size_t i = 0; i < freq.size(); ++i) {
    if (freq[i] == 0 && len[i] == 0) continue;
    ASSERT_GE(len[i], 1);
    ASSERT_LE(len[i], max_bits);
    kraft += std::ldexp(1.0, -len[i]);
    for (size_t j = 0; j < freq.size(); ++j) {
      if (freq[j] > 0 && freq[i] > freq[j]) {
        ASSERT_LE(len[i], len[j]) << i << " " << j;
      }
    }
  }
  EXPECT_DOUBLE_EQ(kraft, 1.0);
}

TEST(Deflate, HuffmanCodeLengthsAreLimitedAndComplete) {
  // Fibonacci frequencies make the deepest possible Huffman tree (one more level per symbol).
  std::vector<uint32_t> fib = {1, 1};
  while (fib.size() < 40) fib.push_back(fib[fib.size() - 1] + fib[fib.size() - 2]);
  ExpectGoodCode(fib, 15);
  ExpectGoodCode(std::vector<uint32_t>(fib.begin(), fib.begin() + 19), 7);
  std::vector<uint32_t> wide(286, 0);
  for (size_t i = 0; i < wide.size(); ++i)
    wide[i] = i % 3 == 0 ? 0 : static_cast<uint32_t>(1 + i * i);
  ExpectGoodCode(wide, 15);
  ExpectGoodCode(std::vector<uint32_t>(288, 5), 15);  // 288 equal: lengths 8 and 9
  std::vector<uint32_t> two(19, 0);
  two[3] = 7;
  two[18] = 1;
  ExpectGoodCode(two, 7);
}

TEST(Deflate, HuffmanCodeLengthsOfOneAndNoSymbol) {
  std::vector<uint32_t> freq(19, 0);
  std::vector<uint8_t> len(19, 9);
  HuffmanCodeLengths(freq.data(), 19, 7, len.data());
  EXPECT_EQ(len, std::vector<uint8_t>(19, 0));
  freq[5] = 10;
  HuffmanCodeLengths(freq.data(), 19, 7, len.data());
  EXPECT_EQ(len[5], 1);
  EXPECT_EQ(len[0], 1);  // a second one-bit code keeps the code complete
  freq.assign(19, 0);
  freq[0] = 3;
  HuffmanCodeLengths(freq.data(), 19, 7, len.data());
  EXPECT_EQ(len[0], 1);
  EXPECT_EQ(len[1], 1);
}

}  // namespace
}  // namespace stereovo
