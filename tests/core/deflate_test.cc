// ZlibCompress (Huffman-only deflate) checked by zlib's own decompressor and by ZlibInflate,
// and the length-limited Huffman code construction.
#include "core/deflate.h"

#include <zlib.h>

#include <cmath>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/inflate.h"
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

TEST(Deflate, RoundTripsThroughZlibAndInflate) {
  std::mt19937 rng(3);
  for (size_t n : {0u, 1u, 2u, 3u, 100u, 65535u, 65536u, 65537u, 200001u}) {
    const std::string random = test::RandomBytes(n, &rng);
    const std::vector<Bytes> inputs = {Bytes(n, 0), Bytes(n, 0xFF),
                                       Bytes(random.begin(), random.end()), Skewed(n, &rng)};
    for (const Bytes& data : inputs) {
      for (int level = 0; level <= 9; ++level) ExpectRoundTrip(data, level);
    }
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
  // Level 0 stores, whatever the data.
  EXPECT_EQ(FirstBlockType(Compress(Bytes(1000, 0), 0)), 0);
  // Levels 1-9 are one algorithm.
  const Bytes data = Skewed(70000, &rng);
  for (int level = 2; level <= 9; ++level) EXPECT_EQ(Compress(data, level), Compress(data, 1));
}

TEST(Deflate, CompressesLikeZlibHuffmanOnly) {
  std::mt19937 rng(6);
  const Bytes data = Skewed(466000, &rng);
  z_stream z{};
  ASSERT_EQ(deflateInit2(&z, 1, Z_DEFLATED, 15, 8, Z_HUFFMAN_ONLY), Z_OK);
  Bytes out(deflateBound(&z, data.size()));
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  ASSERT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  const double zlib_size = static_cast<double>(z.total_out);
  deflateEnd(&z);
  const double ours = static_cast<double>(Compress(data, 1).size());
  EXPECT_LT(ours, 1.02 * zlib_size) << ours << " vs " << zlib_size;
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
