#include "core/deflate.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/crc32.h"

namespace stereovo {

void HuffmanCodeLengths(const uint32_t* freq, int n, int max_bits, uint8_t* lengths) {
  std::fill(lengths, lengths + n, uint8_t{0});
  struct Leaf {
    uint32_t freq;
    int symbol;
  };
  std::vector<Leaf> leaves;
  leaves.reserve(static_cast<size_t>(n));
  for (int s = 0; s < n; ++s) {
    if (freq[s] > 0) leaves.push_back({freq[s], s});
  }
  const int m = static_cast<int>(leaves.size());
  if (m == 0) return;
  if (m == 1) {
    // One bit each for the used symbol and a neighbour: a complete code.
    lengths[leaves[0].symbol] = 1;
    lengths[leaves[0].symbol == 0 ? 1 : 0] = 1;
    return;
  }
  std::stable_sort(leaves.begin(), leaves.end(),
                   [](const Leaf& a, const Leaf& b) { return a.freq < b.freq; });
  // Huffman's construction with two queues: the leaves in frequency order, and the internal
  // nodes, which are created in non-decreasing weight order.
  std::vector<uint64_t> weight(static_cast<size_t>(2 * m - 1));
  std::vector<int> parent(static_cast<size_t>(2 * m - 1), 0);
  for (int i = 0; i < m; ++i) weight[i] = leaves[i].freq;
  int next_leaf = 0;
  int next_node = m;
  for (int node = m; node < 2 * m - 1; ++node) {
    int pair[2];
    for (int& pick : pair) {
      if (next_leaf < m && (next_node >= node || weight[next_leaf] <= weight[next_node])) {
        pick = next_leaf++;
      } else {
        pick = next_node++;
      }
    }
    weight[node] = weight[pair[0]] + weight[pair[1]];
    parent[pair[0]] = node;
    parent[pair[1]] = node;
  }
  std::vector<int> depth(static_cast<size_t>(2 * m - 1), 0);
  for (int k = 2 * m - 3; k >= 0; --k) depth[k] = depth[parent[k]] + 1;
  // Count the leaves per length, then push the ones beyond max_bits up to it and restore
  // the Kraft equality by moving leaves down from the longest shorter length.
  std::array<int, 64> count{};
  for (int i = 0; i < m; ++i) ++count[std::min(depth[i], 63)];
  for (int len = max_bits + 1; len < 64; ++len) {
    count[max_bits] += count[len];
    count[len] = 0;
  }
  uint64_t kraft = 0;
  for (int len = 1; len <= max_bits; ++len) {
    kraft += static_cast<uint64_t>(count[len]) << (max_bits - len);
  }
  while (kraft > (uint64_t{1} << max_bits)) {
    --count[max_bits];
    for (int len = max_bits - 1; len > 0; --len) {
      if (count[len] > 0) {
        --count[len];
        count[len + 1] += 2;
        break;
      }
    }
    --kraft;
  }
  // The least frequent symbols take the longest codes.
  int i = 0;
  for (int len = max_bits; len >= 1; --len) {
    for (int c = 0; c < count[len]; ++c) lengths[leaves[i++].symbol] = static_cast<uint8_t>(len);
  }
}

namespace {

// Little-endian bit writer into a buffer sized by the caller with 8 bytes of slack: Flush()
// stores 8 bytes at once and advances over the whole ones.
class BitWriter {
 public:
  explicit BitWriter(uint8_t* out) : out_(out) {}
  // n <= 32 bits; at most 56 bits may be pending, so flush after every few puts.
  void Put(uint32_t value, int n) {
    bits_ |= uint64_t{value} << count_;
    count_ += n;
  }
  void Flush() {
    std::memcpy(out_, &bits_, 8);  // little-endian hosts (static_assert below)
    out_ += count_ >> 3;
    bits_ >>= count_ & ~7;
    count_ &= 7;
  }
  void PutFlush(uint32_t value, int n) {
    Put(value, n);
    Flush();
  }
  // Pads with zero bits to a byte boundary.
  void Align() {
    if (count_ & 7) count_ += 8 - (count_ & 7);
    Flush();
  }
  uint8_t* position() const { return out_; }
  void SkipTo(uint8_t* p) { out_ = p; }
  uint64_t& bits() { return bits_; }
  int& count() { return count_; }

 private:
  uint8_t* out_;
  uint64_t bits_ = 0;
  int count_ = 0;
};

static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "the bit writer stores little-endian");

uint32_t ReverseBits(uint32_t code, int length) {
  uint32_t r = 0;
  for (int i = 0; i < length; ++i, code >>= 1) r = (r << 1) | (code & 1u);
  return r;
}

// Canonical codes for the lengths, bit-reversed for LSB-first output.
void CanonicalCodes(const uint8_t* lengths, int n, uint16_t* codes) {
  int count[16] = {};
  for (int i = 0; i < n; ++i) ++count[lengths[i]];
  count[0] = 0;
  uint32_t next[17] = {};
  for (int len = 1; len <= 15; ++len) next[len + 1] = (next[len] + count[len]) << 1;
  for (int i = 0; i < n; ++i) {
    codes[i] = lengths[i] ? static_cast<uint16_t>(ReverseBits(next[lengths[i]]++, lengths[i])) : 0;
  }
}

constexpr uint8_t kCodeLenOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                       11, 4,  12, 3, 13, 2, 14, 1, 15};
constexpr int kCodeLenExtra[19] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 2, 3, 7};

// A dynamic block header: the code lengths run-length coded with symbols 16-18.
struct DynamicHeader {
  int hlit = 257;
  int hdist = 2;
  int hclen = 4;
  uint8_t cl_lengths[19] = {};
  uint16_t cl_codes[19] = {};
  std::vector<std::pair<uint8_t, uint8_t>> symbols;  // (code length symbol, extra bits value)
  uint64_t bits = 0;                                 // the header's size in bits

  void Build(const uint8_t* lit_lengths, const uint8_t* dist_lengths) {
    hlit = 286;
    while (hlit > 257 && lit_lengths[hlit - 1] == 0) --hlit;
    uint8_t all[286 + 30];
    std::memcpy(all, lit_lengths, static_cast<size_t>(hlit));
    std::memcpy(all + hlit, dist_lengths, static_cast<size_t>(hdist));
    const int total = hlit + hdist;
    symbols.clear();
    for (int i = 0; i < total;) {
      const uint8_t v = all[i];
      int run = 1;
      while (i + run < total && all[i + run] == v) ++run;
      i += run;
      if (v == 0) {
        while (run >= 11) {
          const int r = std::min(run, 138);
          symbols.emplace_back(18, static_cast<uint8_t>(r - 11));
          run -= r;
        }
        if (run >= 3) {
          symbols.emplace_back(17, static_cast<uint8_t>(run - 3));
          run = 0;
        }
      } else {
        symbols.emplace_back(v, 0);
        --run;
        while (run >= 3) {
          const int r = std::min(run, 6);
          symbols.emplace_back(16, static_cast<uint8_t>(r - 3));
          run -= r;
        }
      }
      for (; run > 0; --run) symbols.emplace_back(v, 0);
    }
    uint32_t freq[19] = {};
    for (const auto& s : symbols) ++freq[s.first];
    HuffmanCodeLengths(freq, 19, 7, cl_lengths);
    CanonicalCodes(cl_lengths, 19, cl_codes);
    hclen = 19;
    while (hclen > 4 && cl_lengths[kCodeLenOrder[hclen - 1]] == 0) --hclen;
    bits = 5 + 5 + 4 + 3 * static_cast<uint64_t>(hclen);
    for (const auto& s : symbols) bits += cl_lengths[s.first] + kCodeLenExtra[s.first];
  }

  void Write(BitWriter* w) const {
    w->PutFlush(static_cast<uint32_t>(hlit - 257), 5);
    w->PutFlush(static_cast<uint32_t>(hdist - 1), 5);
    w->PutFlush(static_cast<uint32_t>(hclen - 4), 4);
    for (int i = 0; i < hclen; ++i) w->PutFlush(cl_lengths[kCodeLenOrder[i]], 3);
    for (const auto& s : symbols) {
      w->Put(cl_codes[s.first], cl_lengths[s.first]);
      w->PutFlush(s.second, kCodeLenExtra[s.first]);
    }
  }
};

// Codes data[0, n) with the literal codes and ends the block.
void WriteLiterals(const uint8_t* data, size_t n, const uint16_t* codes, const uint8_t* lengths,
                   BitWriter* w) {
  // Three codes of at most 15 bits fit beside the up to 7 pending bits between flushes.
  uint64_t bits = w->bits();
  int count = w->count();
  uint8_t* out = w->position();
  const auto put = [&](uint8_t b) {
    bits |= uint64_t{codes[b]} << count;
    count += lengths[b];
  };
  const auto flush = [&] {
    std::memcpy(out, &bits, 8);
    out += count >> 3;
    bits >>= count & ~7;
    count &= 7;
  };
  size_t i = 0;
  for (; i + 3 <= n; i += 3) {
    put(data[i]);
    put(data[i + 1]);
    put(data[i + 2]);
    flush();
  }
  for (; i < n; ++i) {
    put(data[i]);
    flush();
  }
  w->bits() = bits;
  w->count() = count;
  w->SkipTo(out);
  w->PutFlush(codes[256], lengths[256]);
}

void WriteStored(const uint8_t* data, size_t n, bool final_block, BitWriter* w) {
  do {
    const size_t len = std::min<size_t>(n, 65535);
    n -= len;
    w->PutFlush((final_block && n == 0) ? 1u : 0u, 1);
    w->PutFlush(0, 2);
    w->Align();
    uint8_t* p = w->position();
    p[0] = static_cast<uint8_t>(len);
    p[1] = static_cast<uint8_t>(len >> 8);
    p[2] = static_cast<uint8_t>(~len);
    p[3] = static_cast<uint8_t>(~len >> 8);
    if (len > 0) std::memcpy(p + 4, data, len);
    w->SkipTo(p + 4 + len);
    data += len;
  } while (n > 0);
}

// Bits of data coded as stored blocks, counting the worst-case padding.
uint64_t StoredBits(size_t n) { return (n / 65535 + 1) * (3 + 7 + 32) + 8 * uint64_t{n}; }

void WriteHuffmanBlock(const uint8_t* data, size_t n, bool final_block, BitWriter* w) {
  uint32_t freq[286] = {};
  for (size_t i = 0; i < n; ++i) ++freq[data[i]];
  freq[256] = 1;
  uint8_t lengths[286];
  HuffmanCodeLengths(freq, 286, 15, lengths);
  const uint8_t dist_lengths[2] = {1, 1};  // no matches; two one-bit codes keep it complete
  DynamicHeader header;
  header.Build(lengths, dist_lengths);
  uint64_t dynamic_bits = 3 + header.bits;
  uint64_t fixed_bits = 3 + 7;
  for (int s = 0; s < 256; ++s) {
    dynamic_bits += uint64_t{freq[s]} * lengths[s];
    fixed_bits += uint64_t{freq[s]} * (s < 144 ? 8 : 9);
  }
  dynamic_bits += lengths[256];
  const uint64_t stored_bits = StoredBits(n);
  if (stored_bits < dynamic_bits && stored_bits < fixed_bits) {
    WriteStored(data, n, final_block, w);
    return;
  }
  uint16_t codes[288];
  w->PutFlush(final_block ? 1u : 0u, 1);
  if (fixed_bits < dynamic_bits) {
    uint8_t fixed[288];
    for (int s = 0; s < 288; ++s) fixed[s] = s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8;
    CanonicalCodes(fixed, 288, codes);
    w->PutFlush(1, 2);
    WriteLiterals(data, n, codes, fixed, w);
    return;
  }
  CanonicalCodes(lengths, 286, codes);
  w->PutFlush(2, 2);
  header.Write(w);
  WriteLiterals(data, n, codes, lengths, w);
}

}  // namespace

void ZlibCompress(const uint8_t* data, size_t size, int level, std::string* out) {
  if (level < 0 || level > 9) {
    throw std::invalid_argument("zlib compression level must be within [0, 9], got " +
                                std::to_string(level));
  }
  // Every block is written in the smallest of the three forms, so its stored size (two stored
  // blocks of 5 header bytes and up to one padding byte) bounds it; plus the zlib header, the
  // Adler-32 and the slack of the 8-byte flushes.
  const size_t blocks = size / kDeflateBlockBytes + 1;
  const size_t bound = size + blocks * 2 * 6 + 2 + 4 + 64;
  const size_t start = out->size();
  out->resize(start + bound);
  uint8_t* const begin = reinterpret_cast<uint8_t*>(&(*out)[start]);
  begin[0] = 0x78;  // deflate, 32 KiB window
  begin[1] = 0x01;  // fastest algorithm; (0x78 << 8 | 0x01) % 31 == 0
  BitWriter w(begin + 2);
  if (level == 0) {
    WriteStored(data, size, true, &w);
  } else {
    size_t pos = 0;
    do {
      const size_t n = std::min(size - pos, kDeflateBlockBytes);
      WriteHuffmanBlock(data + pos, n, pos + n == size, &w);
      pos += n;
    } while (pos < size);
  }
  w.Align();
  uint8_t* p = w.position();
  const uint32_t adler = Adler32(data, size);
  p[0] = static_cast<uint8_t>(adler >> 24);
  p[1] = static_cast<uint8_t>(adler >> 16);
  p[2] = static_cast<uint8_t>(adler >> 8);
  p[3] = static_cast<uint8_t>(adler);
  out->resize(static_cast<size_t>(p + 4 - reinterpret_cast<uint8_t*>(&(*out)[0])));
}

}  // namespace stereovo
