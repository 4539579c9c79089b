#include "core/io/png_encoder.h"

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <vector>

#include "core/io/crc32.h"
#include "core/io/deflate.h"
#include "core/io/png_paeth.h"

namespace stereovo {

namespace {

void PutBigEndian32(uint32_t v, std::string* out) {
  const char b[4] = {static_cast<char>(v >> 24), static_cast<char>(v >> 16),
                     static_cast<char>(v >> 8), static_cast<char>(v)};
  out->append(b, 4);
}

// Completes the chunk that starts at out[length_at]: 4 bytes left for its length, then its type
// and data up to the end of *out. Fills in the length and appends the CRC.
void FinishChunk(size_t length_at, std::string* out) {
  const size_t data_length = out->size() - length_at - 8;
  for (int i = 0; i < 4; ++i) {
    (*out)[length_at + i] = static_cast<char>(static_cast<uint32_t>(data_length) >> (24 - 8 * i));
  }
  const uint8_t* type = reinterpret_cast<const uint8_t*>(out->data()) + length_at + 4;
  PutBigEndian32(Crc32(type, data_length + 4), out);
}

// Magnitude of a filtered byte read as a signed value, summed over a row: libpng's measure.
uint32_t SignedMagnitudeSum(const uint8_t* row, size_t n) {
  uint32_t sum = 0;
  for (size_t i = 0; i < n; ++i) sum += row[i] < 128 ? row[i] : 256u - row[i];
  return sum;
}

// Writes the filter byte and the filtered row (n bytes, bpp bytes per pixel) to out[0, n].
void FilterRow(const uint8_t* row, const uint8_t* prev, size_t n, size_t bpp, uint8_t* scratch,
               uint8_t* out) {
  // Candidates in libpng's order; a later one must be strictly better to be chosen.
  uint8_t* cand[4] = {scratch, scratch + n, scratch + 2 * n, scratch + 3 * n};
  for (size_t i = 0; i < n; ++i) {
    const int a = i >= bpp ? row[i - bpp] : 0;
    const int b = prev[i];
    const int c = i >= bpp ? prev[i - bpp] : 0;
    cand[0][i] = static_cast<uint8_t>(row[i] - a);
    cand[1][i] = static_cast<uint8_t>(row[i] - b);
    cand[2][i] = static_cast<uint8_t>(row[i] - ((a + b) >> 1));
    cand[3][i] = static_cast<uint8_t>(row[i] - PaethPredictor(a, b, c));
  }
  int best = 0;
  uint32_t best_sum = SignedMagnitudeSum(row, n);
  for (int f = 1; f <= 4; ++f) {
    const uint32_t sum = SignedMagnitudeSum(cand[f - 1], n);
    if (sum < best_sum) {
      best_sum = sum;
      best = f;
    }
  }
  out[0] = static_cast<uint8_t>(best);
  std::memcpy(out + 1, best == 0 ? row : cand[best - 1], n);
}

}  // namespace

std::string EncodePng(const cv::Mat& image, int level) {
  if (image.empty() || (image.type() != CV_8UC1 && image.type() != CV_8UC3)) {
    throw std::invalid_argument("EncodePng needs a non-empty 8-bit gray or BGR image");
  }
  if (level < 0 || level > 9) {
    throw std::invalid_argument("PNG compression level must be within [0, 9], got " +
                                std::to_string(level));
  }
  const size_t width = static_cast<size_t>(image.cols);
  const size_t height = static_cast<size_t>(image.rows);
  const size_t channels = static_cast<size_t>(image.channels());
  const size_t row_bytes = width * channels;
  if (height * (row_bytes + 1) > (size_t{1} << 30)) {
    throw std::invalid_argument("EncodePng: image too large for one IDAT chunk");
  }

  // The filtered rows, each after its filter type byte.
  std::vector<uint8_t> raw(height * (row_bytes + 1));
  std::vector<uint8_t> rgb(channels == 3 ? 2 * row_bytes : 0);
  std::vector<uint8_t> zeros(row_bytes, 0);
  std::vector<uint8_t> scratch(level > 0 ? 4 * row_bytes : 0);
  const uint8_t* prev = zeros.data();
  for (size_t y = 0; y < height; ++y) {
    const uint8_t* row = image.ptr<uint8_t>(static_cast<int>(y));
    if (channels == 3) {
      uint8_t* dst = rgb.data() + (y % 2) * row_bytes;  // this row and the previous one
      for (size_t x = 0; x < row_bytes; x += 3) {
        dst[x] = row[x + 2];
        dst[x + 1] = row[x + 1];
        dst[x + 2] = row[x];
      }
      row = dst;
    }
    uint8_t* out = raw.data() + y * (row_bytes + 1);
    if (level == 0) {
      out[0] = 0;
      std::memcpy(out + 1, row, row_bytes);
    } else {
      FilterRow(row, prev, row_bytes, channels, scratch.data(), out);
    }
    prev = row;
  }

  std::string png("\x89PNG\r\n\x1a\n", 8);
  png.reserve(raw.size() + raw.size() / 64 + 1024);
  size_t chunk = png.size();
  png.append(4, '\0');
  png.append("IHDR", 4);
  PutBigEndian32(static_cast<uint32_t>(width), &png);
  PutBigEndian32(static_cast<uint32_t>(height), &png);
  png.push_back(8);                      // bit depth
  png.push_back(channels == 3 ? 2 : 0);  // color type: RGB or gray
  png.append(3, '\0');                   // deflate, adaptive filtering, no interlace
  FinishChunk(chunk, &png);
  chunk = png.size();
  png.append(4, '\0');
  png.append("IDAT", 4);
  ZlibCompress(raw.data(), raw.size(), level, &png);
  FinishChunk(chunk, &png);
  chunk = png.size();
  png.append(4, '\0');
  png.append("IEND", 4);
  FinishChunk(chunk, &png);
  return png;
}

}  // namespace stereovo
