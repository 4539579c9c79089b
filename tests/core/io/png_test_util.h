#pragma once

// Builds PNG files byte by byte for the codec tests: any color type, bit depth, palette, tRNS,
// interlacing, per-row filter and IDAT split, compressed with zlib, so that the decoder can be
// checked against libpng (through cv::imdecode) on files OpenCV's encoder never writes.
// OpenCvGray is the reference for the decoded pixels.
#include <fcntl.h>
#include <unistd.h>
#include <zlib.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace stereovo::test {

inline uint32_t Crc32(const uint8_t* data, size_t size) {
  return static_cast<uint32_t>(::crc32(::crc32(0, nullptr, 0), data, static_cast<uInt>(size)));
}

inline void PutBigEndian32(uint32_t v, std::string* out) {
  for (int shift = 24; shift >= 0; shift -= 8) out->push_back(static_cast<char>(v >> shift));
}

// Appends a chunk with its length and CRC.
inline void AppendChunk(const std::string& type, const std::string& data, std::string* png) {
  PutBigEndian32(static_cast<uint32_t>(data.size()), png);
  const std::string body = type + data;
  png->append(body);
  PutBigEndian32(Crc32(reinterpret_cast<const uint8_t*>(body.data()), body.size()), png);
}

// Recomputes the CRC of the chunk at byte `at` (after its data was edited).
inline void FixChunkCrc(size_t at, std::string* png) {
  const uint8_t* p = reinterpret_cast<const uint8_t*>(png->data()) + at;
  const uint32_t length = uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
  const uint32_t crc = Crc32(p + 4, length + 4);
  for (int i = 0; i < 4; ++i) (*png)[at + 8 + length + i] = static_cast<char>(crc >> (24 - 8 * i));
}

// Byte offsets of the chunks of a well-formed PNG, with their types.
inline std::vector<std::pair<size_t, std::string>> ChunkOffsets(const std::string& png) {
  std::vector<std::pair<size_t, std::string>> chunks;
  size_t pos = 8;
  while (pos + 12 <= png.size()) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(png.data()) + pos;
    const uint32_t length =
        uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
    chunks.emplace_back(pos, png.substr(pos + 4, 4));
    pos += 12 + length;
  }
  return chunks;
}

inline uint8_t PaethPredictor(int a, int b, int c) {
  const int p = a + b - c;
  const int pa = std::abs(p - a), pb = std::abs(p - b), pc = std::abs(p - c);
  if (pa <= pb && pa <= pc) return static_cast<uint8_t>(a);
  return static_cast<uint8_t>(pb <= pc ? b : c);
}

// Filters one row with filter type `filter` (the textbook definition of PNG's filters).
inline std::vector<uint8_t> FilterRow(int filter, const std::vector<uint8_t>& row,
                                      const std::vector<uint8_t>& prev, size_t bpp) {
  std::vector<uint8_t> out(row.size());
  for (size_t i = 0; i < row.size(); ++i) {
    const int a = i >= bpp ? row[i - bpp] : 0;
    const int b = prev[i];
    const int c = i >= bpp ? prev[i - bpp] : 0;
    int pred = 0;
    switch (filter) {
      case 1:
        pred = a;
        break;
      case 2:
        pred = b;
        break;
      case 3:
        pred = (a + b) / 2;
        break;
      case 4:
        pred = PaethPredictor(a, b, c);
        break;
      default:
        break;
    }
    out[i] = static_cast<uint8_t>(row[i] - pred);
  }
  return out;
}

struct PngSpec {
  uint32_t width = 1;
  uint32_t height = 1;
  int depth = 8;
  int color = 0;
  bool interlaced = false;
  std::string palette;  // PLTE data (RGB triples); written when not empty
  std::string trns;     // tRNS data; written when not empty
  int level = 6;        // zlib level and strategy of the image data
  int strategy = Z_DEFAULT_STRATEGY;
  size_t idat_split = 0;  // 0: one IDAT; else IDAT chunks of this many bytes
  int filter = -1;        // filter type byte of every row; -1: a random valid one per row
};

inline int SamplesPerPixel(int color) {
  return color == 2 ? 3 : color == 4 ? 2 : color == 6 ? 4 : 1;
}

// A PNG of random pixel bytes ANDed with `mask` (a small mask makes repeated colors, so that
// tRNS colors occur) with a random filter per row; palette indices past the palette are left
// as they come. Returns the file.
inline std::string BuildPng(const PngSpec& s, std::mt19937* rng, uint8_t mask = 0xFF) {
  const size_t pixel_bits = static_cast<size_t>(s.depth) * SamplesPerPixel(s.color);
  const size_t bpp = std::max<size_t>(1, pixel_bits / 8);
  struct P {
    uint32_t x0, y0, dx, dy;
  };
  const P adam7[7] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                      {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};
  const P whole = {0, 0, 1, 1};
  std::string raw;
  for (int p = 0; p < (s.interlaced ? 7 : 1); ++p) {
    const P pass = s.interlaced ? adam7[p] : whole;
    const uint32_t w = s.width > pass.x0 ? (s.width - pass.x0 + pass.dx - 1) / pass.dx : 0;
    const uint32_t h = s.height > pass.y0 ? (s.height - pass.y0 + pass.dy - 1) / pass.dy : 0;
    if (w == 0 || h == 0) continue;
    const size_t n = (w * pixel_bits + 7) / 8;
    std::vector<uint8_t> prev(n, 0);
    for (uint32_t y = 0; y < h; ++y) {
      std::vector<uint8_t> row(n);
      for (uint8_t& v : row) v = static_cast<uint8_t>((*rng)() & mask);
      const int filter = s.filter >= 0 ? s.filter : static_cast<int>((*rng)() % 5);
      const std::vector<uint8_t> filtered = FilterRow(filter, row, prev, bpp);
      raw.push_back(static_cast<char>(filter));
      raw.append(filtered.begin(), filtered.end());
      prev = row;
    }
  }
  z_stream z{};
  deflateInit2(&z, s.level, Z_DEFLATED, 15, 8, s.strategy);
  std::string zdata(deflateBound(&z, raw.size()), '\0');
  z.next_in = reinterpret_cast<Bytef*>(raw.data());
  z.avail_in = static_cast<uInt>(raw.size());
  z.next_out = reinterpret_cast<Bytef*>(zdata.data());
  z.avail_out = static_cast<uInt>(zdata.size());
  deflate(&z, Z_FINISH);
  zdata.resize(z.total_out);
  deflateEnd(&z);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string ihdr;
  PutBigEndian32(s.width, &ihdr);
  PutBigEndian32(s.height, &ihdr);
  ihdr.push_back(static_cast<char>(s.depth));
  ihdr.push_back(static_cast<char>(s.color));
  ihdr.push_back(0);
  ihdr.push_back(0);
  ihdr.push_back(s.interlaced ? 1 : 0);
  AppendChunk("IHDR", ihdr, &png);
  AppendChunk("tEXt", std::string("Comment\0test", 12), &png);
  if (!s.palette.empty()) AppendChunk("PLTE", s.palette, &png);
  if (!s.trns.empty()) AppendChunk("tRNS", s.trns, &png);
  const size_t split = s.idat_split == 0 ? zdata.size() : s.idat_split;
  for (size_t at = 0; at < zdata.size(); at += split) {
    AppendChunk("IDAT", zdata.substr(at, split), &png);
  }
  AppendChunk("IEND", "", &png);
  return png;
}

// Sends stderr to /dev/null while it lives: libpng prints warnings about the malformed chunks
// that some tests write on purpose (Google Test reports on stdout).
class QuietStderr {
 public:
  QuietStderr() {
    std::fflush(stderr);
    saved_ = ::dup(2);
    const int null = ::open("/dev/null", O_WRONLY);
    if (null >= 0) {
      ::dup2(null, 2);
      ::close(null);
    }
  }
  ~QuietStderr() {
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
    }
  }
  QuietStderr(const QuietStderr&) = delete;
  QuietStderr& operator=(const QuietStderr&) = delete;

 private:
  int saved_ = -1;
};

// The gray pixels of an image file as ReadGrayImage computed them with OpenCV before the
// project had decoders of its own: cv::imdecode with IMREAD_UNCHANGED (libpng for PNG), 16 bits
// to 8 with convertTo(CV_8U, 1 / 256.), BGR or BGRA to gray with cvtColor. Empty when OpenCV
// cannot decode the file.
inline cv::Mat OpenCvGray(const std::string& bytes) {
  const QuietStderr quiet;  // libpng's warnings about the malformed chunks of some tests
  cv::Mat img = cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_UNCHANGED);
  if (img.empty()) return img;
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  if (img.channels() == 3) {
    cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  }
  return img;
}

// Same type, size and pixels.
inline bool SamePixels(const cv::Mat& a, const cv::Mat& b) {
  return a.type() == b.type() && a.size() == b.size() &&
         (a.empty() || cv::norm(a, b, cv::NORM_INF) == 0);
}

inline std::string ReadFileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

inline void WriteFileBytes(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

// Random bytes.
inline std::string RandomBytes(size_t n, std::mt19937* rng) {
  std::string s(n, '\0');
  for (char& c : s) c = static_cast<char>((*rng)() & 0xFF);
  return s;
}

// Decodes a corrupted file with `decode(bytes, &error)`: either an error with a reason or an
// 8-bit gray image, never a crash. Returns true for an error.
template <typename Decode>
bool DecodeFailsCleanly(const Decode& decode, const std::string& bytes) {
  std::string error;
  const cv::Mat image = decode(bytes, &error);
  if (image.empty()) {
    EXPECT_NE(error, "");
    return true;
  }
  EXPECT_EQ(image.type(), CV_8UC1);
  return false;
}

}  // namespace stereovo::test
