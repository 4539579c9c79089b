#include "core/io/inflate.h"

#include <array>
#include <cstring>
#include <memory>

#include "core/io/crc32.h"

namespace stereovo {

namespace {

// Huffman decoding tables. A code is looked up by its next kRootBits input bits in a primary
// table; codes longer than that continue in a subtable named by the primary entry. One 32-bit
// entry holds:
//   bits 0-7    the bits to consume (code length; for a subtable pointer the root bits; in a
//               subtable, the code length minus the root bits)
//   bits 8-11   extra bits of a length or distance; for a subtable pointer its index bits
//   bits 12-15  flags below (none: a length or distance base)
//   bits 16-31  literal byte, length or distance base, or subtable offset
constexpr uint32_t kLiteral = 1u << 12;
constexpr uint32_t kEndOfBlock = 1u << 13;
constexpr uint32_t kSubtable = 1u << 14;
constexpr uint32_t kInvalid = 1u << 15;

constexpr uint32_t MakeEntry(uint32_t value, uint32_t flags, uint32_t extra, uint32_t bits) {
  return value << 16 | flags | extra << 8 | bits;
}
constexpr uint32_t kInvalidEntry = MakeEntry(0, kInvalid, 0, 1);

constexpr int kLitLenRootBits = 11;
constexpr int kDistRootBits = 8;
constexpr int kCodeLenRootBits = 7;
constexpr int kMaxCodeBits = 15;
// Primary table plus the subtables: a subtable has at most 2^(15 - root) entries and, the
// code being complete, at least two symbols, so there are at most symbols / 2 of them.
constexpr size_t kLitLenTableSize =
    (1u << kLitLenRootBits) + 288 / 2 * (1u << (kMaxCodeBits - kLitLenRootBits));
constexpr size_t kDistTableSize =
    (1u << kDistRootBits) + 32 / 2 * (1u << (kMaxCodeBits - kDistRootBits));
constexpr size_t kCodeLenTableSize = 1u << kCodeLenRootBits;

constexpr uint16_t kLengthBase[29] = {3,  4,  5,  6,   7,   8,   9,   10,  11, 13,
                                      15, 17, 19, 23,  27,  31,  35,  43,  51, 59,
                                      67, 83, 99, 115, 131, 163, 195, 227, 258};
constexpr uint8_t kLengthExtra[29] = {0, 0, 0, 0, 0, 0, 0, 0, 1, 1, 1, 1, 2, 2, 2,
                                      2, 3, 3, 3, 3, 4, 4, 4, 4, 5, 5, 5, 5, 0};
constexpr uint16_t kDistBase[30] = {1,    2,    3,    4,    5,    7,    9,    13,    17,    25,
                                    33,   49,   65,   97,   129,  193,  257,  385,   513,   769,
                                    1025, 1537, 2049, 3073, 4097, 6145, 8193, 12289, 16385, 24577};
constexpr uint8_t kDistExtra[30] = {0, 0, 0, 0, 1, 1, 2, 2,  3,  3,  4,  4,  5,  5,  6,
                                    6, 7, 7, 8, 8, 9, 9, 10, 10, 11, 11, 12, 12, 13, 13};
// Order in which the code length code lengths are sent.
constexpr uint8_t kCodeLenOrder[19] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                       11, 4,  12, 3, 13, 2, 14, 1, 15};

uint32_t LitLenSymbol(int sym) {
  if (sym < 256) return MakeEntry(static_cast<uint32_t>(sym), kLiteral, 0, 0);
  if (sym == 256) return MakeEntry(0, kEndOfBlock, 0, 0);
  if (sym < 286) return MakeEntry(kLengthBase[sym - 257], 0, kLengthExtra[sym - 257], 0);
  return kInvalidEntry & ~0xFFu;  // 286 and 287 have fixed codes but never occur
}

uint32_t DistSymbol(int sym) {
  if (sym < 30) return MakeEntry(kDistBase[sym], 0, kDistExtra[sym], 0);
  return kInvalidEntry & ~0xFFu;  // 30 and 31 likewise
}

uint32_t CodeLenSymbol(int sym) { return MakeEntry(static_cast<uint32_t>(sym), 0, 0, 0); }

uint32_t ReverseBits(uint32_t code, int length) {
  uint32_t r = 0;
  for (int i = 0; i < length; ++i, code >>= 1) r = (r << 1) | (code & 1u);
  return r;
}

// Fills `table` (capacity entries) for the canonical Huffman code given by lengths[0, n).
// A code with no symbols decodes every input as invalid; an incomplete code is an error except
// a single one-bit code when `allow_single` (RFC 1951, 3.2.7). Returns nullptr or the defect.
const char* BuildTable(const uint8_t* lengths, int n, int root, uint32_t (*symbol)(int),
                       bool allow_single, uint32_t* table, size_t capacity) {
  int count[kMaxCodeBits + 1] = {};
  for (int i = 0; i < n; ++i) ++count[lengths[i]];
  count[0] = 0;
  int max_len = 0;
  int left = 1;
  for (int len = 1; len <= kMaxCodeBits; ++len) {
    left = 2 * left - count[len];
    if (left < 0) return "over-subscribed Huffman code";
    if (count[len] > 0) max_len = len;
  }
  const size_t primary = size_t{1} << root;
  for (size_t i = 0; i < primary; ++i) table[i] = kInvalidEntry;
  if (max_len == 0) return nullptr;
  if (left > 0 && !(allow_single && max_len == 1)) return "incomplete Huffman code";

  uint32_t next[kMaxCodeBits + 2] = {};
  for (int len = 1; len <= kMaxCodeBits; ++len) next[len + 1] = (next[len] + count[len]) << 1;
  std::array<uint16_t, 320> reversed{};
  std::array<uint8_t, 1u << kLitLenRootBits> sub_bits{};
  for (int s = 0; s < n; ++s) {
    const int len = lengths[s];
    if (len == 0) continue;
    const uint32_t rev = ReverseBits(next[len]++, len);
    reversed[s] = static_cast<uint16_t>(rev);
    if (len <= root) {
      const uint32_t e = symbol(s) | static_cast<uint32_t>(len);
      for (size_t i = rev; i < primary; i += size_t{1} << len) table[i] = e;
    } else {
      uint8_t& b = sub_bits[rev & (primary - 1)];
      if (len - root > b) b = static_cast<uint8_t>(len - root);
    }
  }
  if (max_len <= root) return nullptr;
  std::array<uint16_t, 1u << kLitLenRootBits> sub_start{};
  size_t cursor = primary;
  for (size_t p = 0; p < primary; ++p) {
    if (sub_bits[p] == 0) continue;
    const size_t size = size_t{1} << sub_bits[p];
    if (cursor + size > capacity) return "Huffman table overflow";  // cannot happen
    table[p] = MakeEntry(static_cast<uint32_t>(cursor), kSubtable, sub_bits[p],
                         static_cast<uint32_t>(root));
    for (size_t i = 0; i < size; ++i) table[cursor + i] = kInvalidEntry;
    sub_start[p] = static_cast<uint16_t>(cursor);
    cursor += size;
  }
  for (int s = 0; s < n; ++s) {
    const int len = lengths[s];
    if (len <= root) continue;
    const uint32_t rev = reversed[s];
    const size_t p = rev & (primary - 1);
    const uint32_t e = symbol(s) | static_cast<uint32_t>(len - root);
    const size_t size = size_t{1} << sub_bits[p];
    for (size_t i = rev >> root; i < size; i += size_t{1} << (len - root)) {
      table[sub_start[p] + i] = e;
    }
  }
  return nullptr;
}

struct Tables {
  uint32_t litlen[kLitLenTableSize];
  uint32_t dist[kDistTableSize];
  uint32_t codelen[kCodeLenTableSize];
};

inline uint64_t LoadLittleEndian64(const uint8_t* p) {
  uint64_t v;
  std::memcpy(&v, p, 8);
#if defined(__BYTE_ORDER__) && __BYTE_ORDER__ == __ORDER_BIG_ENDIAN__
  v = __builtin_bswap64(v);
#endif
  return v;
}

class Inflater {
 public:
  Inflater(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size)
      : in_start_(in),
        in_(in),
        in_end_(in + in_size),
        out_start_(out),
        out_(out),
        out_end_(out + out_size) {}

  std::string Run();

 private:
  // Tops the bit buffer up to at least 56 bits. Past the end of the input it shifts in zero
  // bytes and counts them; more than 8 of them mean that real input was certainly missing (the
  // exact check is made where the stream ends). Returns false then.
  bool Refill() {
    if (in_end_ - in_ >= 8) {
      // Reads 8 bytes, keeps the whole bytes that fit: bits above bit_count_ may already hold
      // the same bytes from the previous refill, which ORs in identical values.
      bits_ |= LoadLittleEndian64(in_) << bit_count_;
      in_ += (63 - bit_count_) >> 3;
      bit_count_ |= 56;
      return true;
    }
    while (bit_count_ < 56) {
      uint64_t byte = 0;
      if (in_ < in_end_) {
        byte = *in_++;
      } else {
        ++overrun_;
      }
      bits_ |= byte << bit_count_;
      bit_count_ += 8;
    }
    return overrun_ <= 8;
  }
  // Takes n <= 32 bits; the caller has refilled enough.
  uint32_t Take(int n) {
    const uint32_t v = static_cast<uint32_t>(bits_ & ((uint64_t{1} << n) - 1));
    bits_ >>= n;
    bit_count_ -= n;
    return v;
  }
  // Drops the bits up to the next byte boundary and returns the offset of the first unread
  // byte, or SIZE_MAX when the stream already ran past the end of the input.
  size_t AlignedPosition() {
    Take(bit_count_ & 7);
    const size_t buffered = static_cast<size_t>(bit_count_) / 8;
    if (buffered < overrun_) return SIZE_MAX;
    return static_cast<size_t>(in_ - in_start_) - (buffered - overrun_);
  }
  // Restarts the bit buffer at byte offset pos.
  void Seek(size_t pos) {
    in_ = in_start_ + pos;
    bits_ = 0;
    bit_count_ = 0;
    overrun_ = 0;
  }

  const char* StoredBlock();
  const char* DynamicTables();
  void FixedTables();
  const char* HuffmanBlock();

  const uint8_t* in_start_;
  const uint8_t* in_;
  const uint8_t* in_end_;
  uint8_t* out_start_;
  uint8_t* out_;
  uint8_t* out_end_;
  uint64_t bits_ = 0;
  int bit_count_ = 0;
  size_t overrun_ = 0;
  std::unique_ptr<Tables> tables_ = std::make_unique<Tables>();
};

const char kTruncated[] = "truncated zlib stream";
const char kOverflow[] = "zlib stream holds more data than expected";

const char* Inflater::StoredBlock() {
  const size_t pos = AlignedPosition();
  const size_t in_size = static_cast<size_t>(in_end_ - in_start_);
  if (pos > in_size || in_size - pos < 4) return kTruncated;
  const uint8_t* p = in_start_ + pos;
  const uint32_t len = p[0] | uint32_t{p[1]} << 8;
  const uint32_t nlen = p[2] | uint32_t{p[3]} << 8;
  if ((len ^ 0xFFFFu) != nlen) return "stored block length check failed";
  if (in_size - pos - 4 < len) return kTruncated;
  if (static_cast<size_t>(out_end_ - out_) < len) return kOverflow;
  if (len > 0) std::memcpy(out_, p + 4, len);  // out_ may be null for an empty output
  out_ += len;
  Seek(pos + 4 + len);
  return nullptr;
}

void Inflater::FixedTables() {
  uint8_t lengths[288];
  for (int i = 0; i < 144; ++i) lengths[i] = 8;
  for (int i = 144; i < 256; ++i) lengths[i] = 9;
  for (int i = 256; i < 280; ++i) lengths[i] = 7;
  for (int i = 280; i < 288; ++i) lengths[i] = 8;
  BuildTable(lengths, 288, kLitLenRootBits, LitLenSymbol, false, tables_->litlen, kLitLenTableSize);
  for (int i = 0; i < 32; ++i) lengths[i] = 5;
  BuildTable(lengths, 32, kDistRootBits, DistSymbol, false, tables_->dist, kDistTableSize);
}

const char* Inflater::DynamicTables() {
  if (!Refill()) return kTruncated;
  const int hlit = static_cast<int>(Take(5)) + 257;
  const int hdist = static_cast<int>(Take(5)) + 1;
  const int hclen = static_cast<int>(Take(4)) + 4;
  if (hlit > 286 || hdist > 30) return "too many length or distance codes";
  uint8_t cl_lengths[19] = {};
  for (int i = 0; i < hclen; ++i) {
    if (bit_count_ < 3 && !Refill()) return kTruncated;
    cl_lengths[kCodeLenOrder[i]] = static_cast<uint8_t>(Take(3));
  }
  if (const char* e = BuildTable(cl_lengths, 19, kCodeLenRootBits, CodeLenSymbol, false,
                                 tables_->codelen, kCodeLenTableSize)) {
    return e;
  }
  uint8_t lengths[286 + 30] = {};
  const int total = hlit + hdist;
  for (int i = 0; i < total;) {
    if (!Refill()) return kTruncated;  // a code (<= 7 bits) and its repeat bits (<= 7)
    const uint32_t e = tables_->codelen[bits_ & (kCodeLenTableSize - 1)];
    if (e & kInvalid) return "invalid code length code";
    Take(static_cast<int>(e & 0xFFu));
    const uint32_t sym = e >> 16;
    if (sym < 16) {
      lengths[i++] = static_cast<uint8_t>(sym);
      continue;
    }
    uint8_t value = 0;
    int repeat = 0;
    if (sym == 16) {
      if (i == 0) return "code length repeat with no previous length";
      value = lengths[i - 1];
      repeat = 3 + static_cast<int>(Take(2));
    } else if (sym == 17) {
      repeat = 3 + static_cast<int>(Take(3));
    } else {
      repeat = 11 + static_cast<int>(Take(7));
    }
    if (repeat > total - i) return "code length repeat past the last code";
    for (; repeat > 0; --repeat) lengths[i++] = value;
  }
  if (lengths[256] == 0) return "no end-of-block code";
  if (const char* e = BuildTable(lengths, hlit, kLitLenRootBits, LitLenSymbol, true,
                                 tables_->litlen, kLitLenTableSize)) {
    return e;
  }
  return BuildTable(lengths + hlit, hdist, kDistRootBits, DistSymbol, true, tables_->dist,
                    kDistTableSize);
}

const char* Inflater::HuffmanBlock() {
  // The state lives in locals here: the output is written through a byte pointer, which may
  // alias anything, so members would be reloaded after every store.
  const uint32_t* const litlen = tables_->litlen;
  const uint32_t* const dist_table = tables_->dist;
  const uint8_t* const in_end = in_end_;
  uint8_t* const out_start = out_start_;
  uint8_t* const out_end = out_end_;
  const uint8_t* in = in_;
  uint8_t* out = out_;
  uint64_t bits = bits_;
  int count = bit_count_;
  size_t overrun = overrun_;
  const auto take = [&](uint32_t n) {
    const uint32_t v = static_cast<uint32_t>(bits & ((uint64_t{1} << n) - 1));
    bits >>= n;
    count -= static_cast<int>(n);
    return v;
  };
  // Refill() on the locals: 56 bits cover the longest length code with its extra bits (15 + 5)
  // and the longest distance code with its extra bits (15 + 13).
  const auto refill = [&] {
    if (in_end - in >= 8) {
      bits |= LoadLittleEndian64(in) << count;
      in += (63 - count) >> 3;
      count |= 56;
      return true;
    }
    while (count < 56) {
      uint64_t byte = 0;
      if (in < in_end) {
        byte = *in++;
      } else {
        ++overrun;
      }
      bits |= byte << count;
      count += 8;
    }
    return overrun <= 8;
  };
  const char* result = nullptr;
  if (!refill()) result = kTruncated;
  // The entry of the next code is looked up before the refill that follows each literal (a
  // literal leaves at least 41 bits), which keeps the refill off the critical path.
  uint32_t e = litlen[bits & ((1u << kLitLenRootBits) - 1)];
  while (result == nullptr) {
    if (e & kSubtable) {
      take(kLitLenRootBits);
      e = litlen[(e >> 16) + (bits & ((1u << ((e >> 8) & 0xFu)) - 1))];
    }
    take(e & 0xFFu);
    if (e & kLiteral) {
      if (out == out_end) {
        result = kOverflow;
        break;
      }
      *out++ = static_cast<uint8_t>(e >> 16);
      e = litlen[bits & ((1u << kLitLenRootBits) - 1)];
      if (!refill()) result = kTruncated;
      continue;
    }
    if (e & (kEndOfBlock | kInvalid)) {
      if (e & kInvalid) result = "invalid literal/length code";
      break;
    }
    const size_t length = (e >> 16) + take((e >> 8) & 0xFu);
    e = dist_table[bits & ((1u << kDistRootBits) - 1)];
    if (e & kSubtable) {
      take(kDistRootBits);
      e = dist_table[(e >> 16) + (bits & ((1u << ((e >> 8) & 0xFu)) - 1))];
    }
    take(e & 0xFFu);
    if (e & kInvalid) {
      result = "invalid distance code";
      break;
    }
    const size_t dist = (e >> 16) + take((e >> 8) & 0xFu);
    if (dist > static_cast<size_t>(out - out_start)) {
      result = "distance too far back";
      break;
    }
    const size_t room = static_cast<size_t>(out_end - out);
    if (length > room) {
      result = kOverflow;
      break;
    }
    uint8_t* dst = out;
    const uint8_t* src = out - dist;
    out += length;
    if (room >= length + 8 && dist >= 8) {
      // Eight bytes at a time: each chunk's source lies at least 8 bytes back, so it has been
      // written already; up to 7 bytes past the match are scratch, overwritten later.
      do {
        uint64_t chunk;
        std::memcpy(&chunk, src, 8);
        std::memcpy(dst, &chunk, 8);
        src += 8;
        dst += 8;
      } while (dst < out);
    } else if (dist == 1) {
      std::memset(dst, *src, length);
    } else {
      for (size_t i = 0; i < length; ++i) dst[i] = src[i];
    }
    if (!refill()) result = kTruncated;
    e = litlen[bits & ((1u << kLitLenRootBits) - 1)];
  }
  in_ = in;
  out_ = out;
  bits_ = bits;
  bit_count_ = count;
  overrun_ = overrun;
  return result;
}

std::string Inflater::Run() {
  const size_t in_size = static_cast<size_t>(in_end_ - in_start_);
  if (in_size < 2) return kTruncated;
  const uint32_t cmf = in_start_[0];
  const uint32_t flg = in_start_[1];
  if ((cmf & 0x0Fu) != 8) return "zlib header: compression method is not deflate";
  if ((cmf >> 4) > 7) return "zlib header: window size above 32 KiB";
  if ((cmf << 8 | flg) % 31 != 0) return "zlib header check failed";
  if (flg & 0x20u) return "zlib header: preset dictionary not supported";
  Seek(2);
  for (bool final_block = false; !final_block;) {
    if (!Refill()) return kTruncated;
    final_block = Take(1) != 0;
    const uint32_t type = Take(2);
    const char* error = nullptr;
    if (type == 0) {
      error = StoredBlock();
    } else if (type == 1) {
      FixedTables();
      error = HuffmanBlock();
    } else if (type == 2) {
      error = DynamicTables();
      if (error == nullptr) error = HuffmanBlock();
    } else {
      error = "invalid block type";
    }
    if (error != nullptr) return error;
  }
  const size_t pos = AlignedPosition();
  if (pos > in_size || in_size - pos < 4) return kTruncated;
  const size_t produced = static_cast<size_t>(out_ - out_start_);
  const size_t expected = static_cast<size_t>(out_end_ - out_start_);
  if (produced != expected) {
    return "zlib stream ends after " + std::to_string(produced) + " of " +
           std::to_string(expected) + " bytes";
  }
  const uint8_t* a = in_start_ + pos;
  const uint32_t stored = uint32_t{a[0]} << 24 | uint32_t{a[1]} << 16 | uint32_t{a[2]} << 8 | a[3];
  if (Adler32(out_start_, produced) != stored) return "Adler-32 mismatch";
  return "";
}

}  // namespace

std::string ZlibInflate(const uint8_t* in, size_t in_size, uint8_t* out, size_t out_size) {
  return Inflater(in, in_size, out, out_size).Run();
}

}  // namespace stereovo
