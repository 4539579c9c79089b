#include "core/io/deflate.h"

#include <algorithm>
#include <array>
#include <cstring>
#include <stdexcept>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/io/crc32.h"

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

// Codes data[0, n) with the literal codes.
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

constexpr uint16_t kLengthBase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr int kMinMatch = 3;
constexpr int kMaxMatch = 258;

// The literal/length symbol (257-285) of a match length, with its extra bits.
struct LengthCode {
  uint16_t symbol;
  uint8_t extra_bits;
  uint16_t extra;
};

constexpr std::array<LengthCode, kMaxMatch + 1> MakeLengthCodes() {
  std::array<LengthCode, kMaxMatch + 1> codes{};
  for (int s = 0; s < 29; ++s) {
    for (int e = 0; e < (1 << kLengthExtra[s]); ++e) {
      // 284 with extra bits 31 would be 258 too, which has its own symbol 285.
      const int length = kLengthBase[s] + e;
      if (length < kMaxMatch || s == 28) {
        codes[length] = {static_cast<uint16_t>(257 + s), kLengthExtra[s], static_cast<uint16_t>(e)};
      }
    }
  }
  return codes;
}
constexpr std::array<LengthCode, kMaxMatch + 1> kLengthCodes = MakeLengthCodes();

uint64_t Load64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
  return v;
}

// How many of the bytes p[0, limit) repeat the byte before them, up to the first that does not.
size_t RunLength(const uint8_t* p, size_t limit) {
  size_t n = 0;
  for (; n + 8 <= limit; n += 8) {
    const uint64_t x = Load64(p + n) ^ Load64(p + n - 1);
    if (x != 0) return n + (static_cast<size_t>(__builtin_ctzll(x)) >> 3);
  }
  while (n < limit && p[n] == p[n - 1]) ++n;
  return n;
}

// A match of distance 1: block[start, start + length) repeats the byte before it.
struct Run {
  uint32_t start;  // in the block
  uint32_t length;
};

// The runs of data[begin, end), found greedily in one scan: at the first position where the next
// kMinMatch or more bytes repeat the byte before them, as many of them as there are up to
// kMaxMatch and the end, then on after them. A run may start at `begin`, repeating the last byte
// of the previous block, but not at data[0].
void FindRuns(const uint8_t* data, size_t begin, size_t end, std::vector<Run>* runs) {
  runs->clear();
  // The run at i, if any; how far to move on.
  const auto take = [&](size_t i) -> size_t {
    const size_t length = RunLength(data + i, std::min<size_t>(kMaxMatch, end - i));
    if (length < kMinMatch) return 1;
    runs->push_back({static_cast<uint32_t>(i - begin), static_cast<uint32_t>(length)});
    return length;
  };
  size_t i = begin == 0 ? 1 : begin;
  // Many positions at once, skipping to where three bytes in a row equal their predecessors.
#if defined(__SSE2__)
  while (i + 32 <= end) {
    const __m128i* p = reinterpret_cast<const __m128i*>(data + i);
    const __m128i* q = reinterpret_cast<const __m128i*>(data + i - 1);
    const uint32_t lo = static_cast<uint32_t>(
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(p), _mm_loadu_si128(q))));
    const uint32_t hi = static_cast<uint32_t>(
        _mm_movemask_epi8(_mm_cmpeq_epi8(_mm_loadu_si128(p + 1), _mm_loadu_si128(q + 1))));
    const uint32_t equal = lo | hi << 16;                          // bit k: byte i + k
    const uint32_t triples = equal & (equal >> 1) & (equal >> 2);  // positions 0-29 tested
    if (triples == 0) {
      i += 30;
      continue;
    }
    i += static_cast<size_t>(__builtin_ctz(triples));
    i += take(i);
  }
#else
  while (i + 8 <= end) {
    constexpr uint64_t kLow7 = 0x7F7F7F7F7F7F7F7Full;
    const uint64_t x = Load64(data + i) ^ Load64(data + i - 1);
    const uint64_t zero = ~(((x & kLow7) + kLow7) | x | kLow7);  // high bit of each 0 byte
    const uint64_t triples = zero & (zero >> 8) & (zero >> 16);  // positions 0-5 tested
    if (triples == 0) {
      i += 6;
      continue;
    }
    i += static_cast<size_t>(__builtin_ctzll(triples)) >> 3;
    i += take(i);
  }
#endif
  while (i + kMinMatch <= end) i += take(i);
}

int FixedLitLenBits(int s) { return s < 144 ? 8 : s < 256 ? 9 : s < 280 ? 7 : 8; }

// The distance code of the dynamic blocks. Every run has distance 1, distance code 0, which
// gets the one-bit code 0 (in the fixed code five 0 bits); a second one-bit code completes the
// code, as blocks without runs need too.
constexpr uint8_t kDistLengths[2] = {1, 1};

// A block's literal/length code fitted to its token frequencies, and the block's size with it
// and with the fixed codes.
struct BlockCode {
  uint8_t lengths[286];
  DynamicHeader header;
  uint64_t dynamic_bits = 0;
  uint64_t fixed_bits = 0;

  // freq: of the literals, the end of block and the length symbols; runs: how many;
  // extra_bits: their length extra bits.
  void Fit(const uint32_t* freq, uint64_t runs, uint64_t extra_bits) {
    HuffmanCodeLengths(freq, 286, 15, lengths);
    header.Build(lengths, kDistLengths);
    dynamic_bits = 3 + header.bits + extra_bits + runs * kDistLengths[0];
    fixed_bits = 3 + extra_bits + runs * 5;
    for (int s = 0; s < 286; ++s) {
      dynamic_bits += uint64_t{freq[s]} * lengths[s];
      fixed_bits += uint64_t{freq[s]} * FixedLitLenBits(s);
    }
  }
};

// Codes block[0, n) as literals and the runs, each its length and distance 1 (dist_bits zero
// bits: distance code 0), and ends the block.
void WriteTokens(const uint8_t* block, size_t n, const Run* runs, size_t run_count,
                 const uint16_t* codes, const uint8_t* lengths, int dist_bits, BitWriter* w) {
  size_t pos = 0;
  for (size_t r = 0; r < run_count; ++r) {
    const Run& run = runs[r];
    WriteLiterals(block + pos, run.start - pos, codes, lengths, w);
    // At most 15 + 5 + 5 bits beside the up to 7 pending.
    const LengthCode& len = kLengthCodes[run.length];
    w->Put(codes[len.symbol], lengths[len.symbol]);
    w->Put(len.extra, len.extra_bits);
    w->PutFlush(0, dist_bits);
    pos = run.start + run.length;
  }
  WriteLiterals(block + pos, n - pos, codes, lengths, w);
  w->PutFlush(codes[256], lengths[256]);
}

// Codes data[begin, begin + n) as one block (or stored blocks) in the smallest of: a fitted
// or the fixed code, each with the runs (when there are any) or only literals, or stored.
void WriteBlock(const uint8_t* data, size_t begin, size_t n, bool final_block,
                std::vector<Run>* runs, BitWriter* w) {
  const uint8_t* block = data + begin;
  uint32_t freq[286] = {};
  for (size_t i = 0; i < n; ++i) ++freq[block[i]];
  freq[256] = 1;
  BlockCode plain;
  plain.Fit(freq, 0, 0);
  FindRuns(data, begin, begin + n, runs);
  BlockCode matched;
  if (!runs->empty()) {
    uint64_t extra_bits = 0;
    for (const Run& run : *runs) {
      freq[block[run.start]] -= run.length;
      const LengthCode& len = kLengthCodes[run.length];
      ++freq[len.symbol];
      extra_bits += len.extra_bits;
    }
    matched.Fit(freq, runs->size(), extra_bits);
  }
  // 0 stored, 1 fixed, 2 dynamic. On a tie: dynamic before fixed before stored, and literals
  // only before runs.
  uint64_t best_bits = plain.dynamic_bits;
  int best = 2;
  bool use_runs = false;
  const auto consider = [&](uint64_t bits, int type, bool with_runs) {
    if (bits < best_bits) {
      best_bits = bits;
      best = type;
      use_runs = with_runs;
    }
  };
  consider(plain.fixed_bits, 1, false);
  consider(StoredBits(n), 0, false);
  if (!runs->empty()) {
    consider(matched.dynamic_bits, 2, true);
    consider(matched.fixed_bits, 1, true);
  }
  if (best == 0) {
    WriteStored(block, n, final_block, w);
    return;
  }
  const Run* run_data = use_runs ? runs->data() : nullptr;
  const size_t run_count = use_runs ? runs->size() : 0;
  uint16_t codes[288];
  w->PutFlush(final_block ? 1u : 0u, 1);
  if (best == 1) {
    uint8_t fixed[288];
    for (int s = 0; s < 288; ++s) fixed[s] = static_cast<uint8_t>(FixedLitLenBits(s));
    CanonicalCodes(fixed, 288, codes);
    w->PutFlush(1, 2);
    WriteTokens(block, n, run_data, run_count, codes, fixed, 5, w);
    return;
  }
  const BlockCode& code = use_runs ? matched : plain;
  CanonicalCodes(code.lengths, 286, codes);
  w->PutFlush(2, 2);
  code.header.Write(w);
  WriteTokens(block, n, run_data, run_count, codes, code.lengths, kDistLengths[0], w);
}

}  // namespace

void ZlibCompress(const uint8_t* data, size_t size, int level, std::string* out) {
  if (level < 0 || level > 9) {
    throw std::invalid_argument("zlib compression level must be within [0, 9], got " +
                                std::to_string(level));
  }
  // Every block is written in the smallest of its forms, so its stored size (two stored blocks
  // of 5 header bytes and up to one padding byte) bounds it; plus the zlib header, the Adler-32
  // and the slack of the 8-byte flushes.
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
    std::vector<Run> runs;
    size_t pos = 0;
    do {
      const size_t n = std::min(size - pos, kDeflateBlockBytes);
      WriteBlock(data, pos, n, pos + n == size, &runs, &w);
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
