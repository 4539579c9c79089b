// ZlibInflate against zlib's own compressor (every level, strategy, window and memory level),
// on hand-made streams for each block type and RFC 1951 corner case, and on broken streams,
// which must give an error, never a crash (the sanitizer build runs these too).
#include "core/io/inflate.h"

#include <zlib.h>

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/crc32.h"
#include "png_test_util.h"

namespace stereovo {
namespace {

using Bytes = std::vector<uint8_t>;

Bytes ToBytes(const std::string& s) { return Bytes(s.begin(), s.end()); }

Bytes ZlibDeflate(const Bytes& data, int level, int strategy, int window_bits = 15,
                  int mem_level = 8) {
  z_stream z{};
  EXPECT_EQ(deflateInit2(&z, level, Z_DEFLATED, window_bits, mem_level, strategy), Z_OK);
  Bytes out(deflateBound(&z, data.size()) + 16);
  z.next_in = const_cast<Bytef*>(data.data());
  z.avail_in = static_cast<uInt>(data.size());
  z.next_out = out.data();
  z.avail_out = static_cast<uInt>(out.size());
  EXPECT_EQ(deflate(&z, Z_FINISH), Z_STREAM_END);
  out.resize(z.total_out);
  deflateEnd(&z);
  return out;
}

std::string Inflate(const Bytes& stream, size_t out_size, Bytes* out) {
  out->assign(out_size, 0xAA);
  return ZlibInflate(stream.data(), stream.size(), out->data(), out->size());
}

// Test inputs of different kinds: matches at every distance class, long runs, noise.
std::vector<Bytes> Corpus() {
  std::mt19937 rng(5);
  std::vector<Bytes> corpus;
  corpus.push_back({});
  corpus.push_back({42});
  corpus.push_back(Bytes(100000, 0));
  corpus.push_back(ToBytes(test::RandomBytes(70000, &rng)));
  // Text-like: words from a small dictionary, so matches of many lengths and distances.
  const char* words[] = {"stereo ", "odometry ", "keyframe ", "bundle ", "adjustment ",
                         "the ",    "a ",        "PNG ",      "zlib\n",  "Huffman "};
  std::string text;
  while (text.size() < 300000) text += words[rng() % 10];
  corpus.push_back(ToBytes(text));
  // Short periods (the copy paths for distances 1..9) with occasional noise.
  Bytes periodic;
  for (int period = 1; period <= 9; ++period) {
    for (int i = 0; i < 5000; ++i) {
      periodic.push_back(static_cast<uint8_t>(rng() % 50 == 0 ? rng() : (i % period) * 37));
    }
  }
  corpus.push_back(periodic);
  // An image-like ramp with noise (many literals, some matches).
  Bytes ramp;
  for (int i = 0; i < 200000; ++i) ramp.push_back(static_cast<uint8_t>(i / 7 + rng() % 3));
  corpus.push_back(ramp);
  // Far matches: a random block repeated 32 KiB back.
  Bytes far = ToBytes(test::RandomBytes(32768, &rng));
  far.insert(far.end(), far.begin(), far.begin() + 20000);
  corpus.push_back(far);
  return corpus;
}

TEST(Inflate, MatchesZlibAtEveryLevelAndStrategy) {
  const int strategies[] = {Z_DEFAULT_STRATEGY, Z_FILTERED, Z_HUFFMAN_ONLY, Z_RLE, Z_FIXED};
  int streams = 0;
  for (const Bytes& data : Corpus()) {
    for (int level = 0; level <= 9; ++level) {
      for (int strategy : strategies) {
        const Bytes z = ZlibDeflate(data, level, strategy);
        Bytes out;
        ASSERT_EQ(Inflate(z, data.size(), &out), "")
            << "size " << data.size() << " level " << level << " strategy " << strategy;
        ASSERT_EQ(out, data);
        ++streams;
      }
    }
  }
  EXPECT_EQ(streams, 8 * 10 * 5);
}

TEST(Inflate, MatchesZlibWithSmallWindowsAndMemoryLevels) {
  const std::vector<Bytes> corpus = Corpus();
  for (int window_bits = 9; window_bits <= 15; window_bits += 2) {
    for (int mem_level = 1; mem_level <= 9; mem_level += 4) {
      for (size_t k = 3; k < corpus.size(); ++k) {
        const Bytes z = ZlibDeflate(corpus[k], 6, Z_DEFAULT_STRATEGY, window_bits, mem_level);
        Bytes out;
        ASSERT_EQ(Inflate(z, corpus[k].size(), &out), "") << window_bits << " " << mem_level;
        ASSERT_EQ(out, corpus[k]);
      }
    }
  }
}

// Bit writer for hand-made streams (LSB first, as deflate packs them).
class Bits {
 public:
  Bits& Put(uint32_t value, int n) {
    for (int i = 0; i < n; ++i) PutBit((value >> i) & 1u);
    return *this;
  }
  // A Huffman code is sent most significant bit first.
  Bits& Code(uint32_t code, int n) {
    for (int i = n - 1; i >= 0; --i) PutBit((code >> i) & 1u);
    return *this;
  }
  Bits& Align() {
    while (count_ % 8 != 0) PutBit(0);
    return *this;
  }
  Bits& Byte(uint8_t b) {
    Align();
    bytes_.push_back(b);
    count_ += 8;
    return *this;
  }
  // zlib header before, Adler-32 of `content` after.
  Bytes Zlib(const Bytes& content) const {
    Bytes out;
    out.reserve(bytes_.size() + 6);
    out.push_back(0x78);
    out.push_back(0x01);
    for (uint8_t b : bytes_) out.push_back(b);
    const uint32_t a = Adler32(content.data(), content.size());
    for (int s = 24; s >= 0; s -= 8) out.push_back(static_cast<uint8_t>(a >> s));
    return out;
  }

 private:
  void PutBit(uint32_t bit) {
    if (count_ % 8 == 0) bytes_.push_back(0);
    bytes_.back() |= static_cast<uint8_t>(bit << (count_ % 8));
    ++count_;
  }
  Bytes bytes_;
  size_t count_ = 0;
};

// Fixed-code literal (0..143: 8 bits from 0x30; 144..255: 9 bits from 0x190).
void FixedLiteral(Bits* b, int lit) {
  if (lit < 144) {
    b->Code(0x30 + lit, 8);
  } else {
    b->Code(0x190 + lit - 144, 9);
  }
}
void FixedEnd(Bits* b) { b->Code(0, 7); }

TEST(Inflate, StoredBlocks) {
  Bits b;
  b.Put(0, 1).Put(0, 2).Byte(3).Byte(0).Byte(0xFC).Byte(0xFF).Byte('a').Byte('b').Byte('c');
  b.Put(0, 1).Put(0, 2).Byte(0).Byte(0).Byte(0xFF).Byte(0xFF);  // empty stored block
  b.Put(1, 1).Put(0, 2).Byte(1).Byte(0).Byte(0xFE).Byte(0xFF).Byte('d');
  const Bytes expected = {'a', 'b', 'c', 'd'};
  Bytes out;
  EXPECT_EQ(Inflate(b.Zlib(expected), 4, &out), "");
  EXPECT_EQ(out, expected);
}

TEST(Inflate, FixedBlockWithMatches) {
  Bits b;
  b.Put(1, 1).Put(1, 2);
  FixedLiteral(&b, 'x');
  FixedLiteral(&b, 200);
  // Length 10 (symbol 264, code 7 bits 0b0001000), distance 2 (symbol 1, 5 bits).
  b.Code(264 - 256, 7).Code(1, 5);
  // Length 258 (symbol 285, 8 bits 0b11000101), distance 1 (symbol 0).
  b.Code(0xC5, 8).Code(0, 5);
  FixedEnd(&b);
  Bytes expected = {'x', 200};
  for (int i = 0; i < 10; ++i) expected.push_back(expected[expected.size() - 2]);
  for (int i = 0; i < 258; ++i) expected.push_back(expected.back());
  Bytes out;
  EXPECT_EQ(Inflate(b.Zlib(expected), expected.size(), &out), "");
  EXPECT_EQ(out, expected);
}

// A dynamic block header from literal/length and distance code lengths, each length sent
// as itself (no repeat codes) with a code length code in which every length 0..15 has 4 bits.
void DynamicHeader(Bits* b, const std::vector<int>& lit, const std::vector<int>& dist) {
  b->Put(lit.size() - 257, 5).Put(dist.size() - 1, 5).Put(19 - 4, 4);
  const int order[19] = {16, 17, 18, 0, 8, 7, 9, 6, 10, 5, 11, 4, 12, 3, 13, 2, 14, 1, 15};
  for (int sym : order) b->Put(sym < 16 ? 4 : 0, 3);
  // 16 symbols of 4 bits: symbol s has code s.
  for (int len : lit) b->Code(len, 4);
  for (int len : dist) b->Code(len, 4);
}

TEST(Inflate, DynamicBlockWithASingleDistanceCode) {
  // Literal/length code: 'a' and 256 and 257 (length 3) with lengths 1, 2, 2; one distance code
  // (symbol 0) of one bit: incomplete, which RFC 1951 allows.
  std::vector<int> lit(258, 0);
  lit['a'] = 1;
  lit[256] = 2;
  lit[257] = 2;
  Bits b;
  b.Put(1, 1).Put(2, 2);
  DynamicHeader(&b, lit, {1});
  // Codes: 'a' = 0, 256 = 10, 257 = 11.
  b.Code(0, 1).Code(3, 2).Code(0, 1).Code(2, 2);
  const Bytes expected = {'a', 'a', 'a', 'a'};
  Bytes out;
  EXPECT_EQ(Inflate(b.Zlib(expected), 4, &out), "");
  EXPECT_EQ(out, expected);
}

TEST(Inflate, DynamicBlockWithOnlyAnEndCode) {
  std::vector<int> lit(257, 0);
  lit[256] = 1;  // a single one-bit code
  Bits b;
  b.Put(1, 1).Put(2, 2);
  DynamicHeader(&b, lit, {0});  // no distance codes at all
  b.Code(0, 1);
  Bytes out;
  EXPECT_EQ(Inflate(b.Zlib({}), 0, &out), "");
}

TEST(Inflate, LongCodesUseTheSubtables) {
  // Lengths 1, 2, ..., 14, 15, 15: complete, with codes longer than the 11-bit root table.
  std::vector<int> lit(258, 0);
  const int symbols[16] = {'A', 'B', 'C', 'D', 'E', 'F', 'G', 'H',
                           'I', 'J', 'K', 'L', 'M', 'N', 256, 257};
  for (int i = 0; i < 14; ++i) lit[symbols[i]] = i + 1;
  lit[256] = 15;
  lit[257] = 15;
  Bits b;
  b.Put(1, 1).Put(2, 2);
  DynamicHeader(&b, lit, {1});
  // Canonical codes: length k (k < 15) has code 2^k - 2 (k ones then a zero, MSB first).
  Bytes expected;
  for (int i = 13; i >= 0; --i) {
    b.Code((1u << (i + 1)) - 2, i + 1);
    expected.push_back(static_cast<uint8_t>(symbols[i]));
  }
  b.Code(0x7FFF, 15).Code(0, 1);  // 257 (length 3), distance 1
  for (int i = 0; i < 3; ++i) expected.push_back(expected.back());
  b.Code(0x7FFE, 15);  // end of block
  Bytes out;
  EXPECT_EQ(Inflate(b.Zlib(expected), expected.size(), &out), "");
  EXPECT_EQ(out, expected);
}

TEST(Inflate, RejectsBadHeaders) {
  const Bytes good = ZlibDeflate({1, 2, 3}, 6, Z_DEFAULT_STRATEGY);
  Bytes out;
  Bytes bad = good;
  bad[0] = 0x79;  // compression method 9
  EXPECT_NE(Inflate(bad, 3, &out).find("not deflate"), std::string::npos);
  bad = good;
  bad[0] = 0x88;  // window 2^16
  bad[1] = 0x1C;
  EXPECT_NE(Inflate(bad, 3, &out).find("window"), std::string::npos);
  bad = good;
  bad[1] ^= 1;
  EXPECT_NE(Inflate(bad, 3, &out).find("header check"), std::string::npos);
  bad = {0x78, 0xBB};  // preset dictionary (0x78BB % 31 == 0)
  EXPECT_NE(Inflate(bad, 3, &out).find("dictionary"), std::string::npos);
  EXPECT_NE(Inflate({0x78}, 3, &out).find("truncated"), std::string::npos);
  EXPECT_NE(Inflate({}, 0, &out).find("truncated"), std::string::npos);
}

std::string InflateBits(const Bits& b, size_t out_size, const Bytes& content = {}) {
  Bytes out;
  return Inflate(b.Zlib(content), out_size, &out);
}

TEST(Inflate, RejectsBadBlocks) {
  {
    Bits b;
    b.Put(1, 1).Put(3, 2);
    EXPECT_EQ(InflateBits(b, 0), "invalid block type");
  }
  {
    Bits b;
    b.Put(1, 1).Put(0, 2).Byte(3).Byte(0).Byte(0xFC).Byte(0xFE);
    EXPECT_EQ(InflateBits(b, 3), "stored block length check failed");
  }
  {
    Bits b;  // HLIT 287 (field 30)
    b.Put(1, 1).Put(2, 2).Put(30, 5).Put(0, 5).Put(0, 4);
    EXPECT_EQ(InflateBits(b, 0), "too many length or distance codes");
  }
  {
    Bits b;  // three code length codes of one bit: over-subscribed
    b.Put(1, 1).Put(2, 2).Put(0, 5).Put(0, 5).Put(0, 4);
    b.Put(1, 3).Put(1, 3).Put(1, 3).Put(0, 3);
    EXPECT_EQ(InflateBits(b, 0), "over-subscribed Huffman code");
  }
  {
    Bits b;  // one code length code of two bits: incomplete
    b.Put(1, 1).Put(2, 2).Put(0, 5).Put(0, 5).Put(0, 4);
    b.Put(2, 3).Put(0, 3).Put(0, 3).Put(0, 3);
    EXPECT_EQ(InflateBits(b, 0), "incomplete Huffman code");
  }
  {
    Bits b;  // first code length is a repeat (16)
    b.Put(1, 1).Put(2, 2).Put(0, 5).Put(0, 5).Put(0, 4);
    b.Put(1, 3).Put(1, 3).Put(0, 3).Put(0, 3);  // 16 and 17 have one bit each
    b.Code(0, 1).Put(0, 2);
    EXPECT_EQ(InflateBits(b, 0), "code length repeat with no previous length");
  }
  {
    Bits b;  // zeros (18 = 11..138) run past hlit + hdist = 258
    b.Put(1, 1).Put(2, 2).Put(0, 5).Put(0, 5).Put(0, 4);
    b.Put(0, 3).Put(1, 3).Put(1, 3).Put(0, 3);  // 17 and 18 have one bit each
    b.Code(1, 1).Put(127, 7).Code(1, 1).Put(127, 7);
    EXPECT_EQ(InflateBits(b, 0), "code length repeat past the last code");
  }
  {
    std::vector<int> lit(257, 0);
    lit['a'] = 1;
    lit['b'] = 1;  // no code for 256
    Bits b;
    b.Put(1, 1).Put(2, 2);
    DynamicHeader(&b, lit, {1});
    EXPECT_EQ(InflateBits(b, 0), "no end-of-block code");
  }
  {
    std::vector<int> lit(257, 0);
    lit['a'] = 2;
    lit[256] = 2;  // two 2-bit codes of four: incomplete
    Bits b;
    b.Put(1, 1).Put(2, 2);
    DynamicHeader(&b, lit, {1});
    EXPECT_EQ(InflateBits(b, 0), "incomplete Huffman code");
  }
  {
    Bits b;  // fixed code symbol 286 (8 bits 0b11000110)
    b.Put(1, 1).Put(1, 2).Code(0xC6, 8);
    EXPECT_EQ(InflateBits(b, 0), "invalid literal/length code");
  }
  {
    Bits b;  // 'a', then length 3 with fixed distance code 30
    b.Put(1, 1).Put(1, 2);
    FixedLiteral(&b, 'a');
    b.Code(257 - 256, 7).Code(30, 5);
    EXPECT_EQ(InflateBits(b, 4), "invalid distance code");
  }
  {
    Bits b;  // 'a', then length 3 at distance 2
    b.Put(1, 1).Put(1, 2);
    FixedLiteral(&b, 'a');
    b.Code(257 - 256, 7).Code(1, 5);
    FixedEnd(&b);
    EXPECT_EQ(InflateBits(b, 4), "distance too far back");
  }
}

TEST(Inflate, RejectsTheWrongAmountOfOutput) {
  const Bytes data = Corpus()[4];
  for (int strategy : {Z_DEFAULT_STRATEGY, Z_HUFFMAN_ONLY}) {
    for (int level : {0, 1, 9}) {
      const Bytes z = ZlibDeflate(data, level, strategy);
      Bytes out;
      EXPECT_EQ(Inflate(z, data.size() - 1, &out), "zlib stream holds more data than expected");
      EXPECT_EQ(Inflate(z, data.size() - 300, &out), "zlib stream holds more data than expected");
      EXPECT_EQ(Inflate(z, 0, &out), "zlib stream holds more data than expected");
      EXPECT_EQ(Inflate(z, data.size() + 1, &out), "zlib stream ends after " +
                                                       std::to_string(data.size()) + " of " +
                                                       std::to_string(data.size() + 1) + " bytes");
    }
  }
}

TEST(Inflate, RejectsABadAdlerButIgnoresTrailingBytes) {
  const Bytes data = Corpus()[5];
  Bytes z = ZlibDeflate(data, 6, Z_DEFAULT_STRATEGY);
  Bytes out;
  Bytes with_tail = z;
  with_tail.insert(with_tail.end(), {1, 2, 3});
  EXPECT_EQ(Inflate(with_tail, data.size(), &out), "");
  z.back() ^= 0x10;
  EXPECT_EQ(Inflate(z, data.size(), &out), "Adler-32 mismatch");
}

TEST(Inflate, EveryTruncationIsAnError) {
  const std::vector<Bytes> corpus = Corpus();
  for (size_t k : {1u, 4u, 5u}) {
    for (int level : {0, 1, 6}) {
      const Bytes z = ZlibDeflate(corpus[k], level, Z_DEFAULT_STRATEGY);
      const size_t step = std::max<size_t>(1, z.size() / 3000);
      for (size_t n = 0; n < z.size(); n += step) {
        Bytes cut(z.begin(), z.begin() + static_cast<long>(n));
        Bytes out;
        EXPECT_NE(Inflate(cut, corpus[k].size(), &out), "") << "cut at " << n << " of " << z.size();
      }
    }
  }
}

TEST(Inflate, CorruptStreamsNeverCrash) {
  // Flipped bits: an error, or (when only unused bits changed) the right amount of output.
  std::mt19937 rng(11);
  const std::vector<Bytes> corpus = Corpus();
  std::vector<Bytes> streams;
  for (size_t k = 3; k < 8; ++k) streams.push_back(ZlibDeflate(corpus[k], 6, Z_DEFAULT_STRATEGY));
  int errors = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    const Bytes& data = corpus[3 + trial % 5];
    Bytes z = streams[trial % 5];
    for (int f = 0; f < 1 + trial % 3; ++f)
      z[rng() % z.size()] ^= static_cast<uint8_t>(1u << (rng() % 8));
    Bytes out;
    const size_t out_size = trial % 7 == 0 ? data.size() / 2 : data.size();
    if (!Inflate(z, out_size, &out).empty()) ++errors;
  }
  EXPECT_GT(errors, 2900);
  // Random bytes behind a valid header.
  for (int trial = 0; trial < 3000; ++trial) {
    Bytes z = {0x78, 0x01};
    const std::string noise = test::RandomBytes(1 + rng() % 2000, &rng);
    z.insert(z.end(), noise.begin(), noise.end());
    Bytes out;
    Inflate(z, rng() % 5000, &out);
  }
}

}  // namespace
}  // namespace stereovo
