#include "core/io/png_decoder.h"

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <vector>

#include "core/io/crc32.h"
#include "core/io/inflate.h"
#include "core/io/png_paeth.h"

namespace stereovo {

namespace {

constexpr char kSignature[] = "\x89PNG\r\n\x1a\n";

uint32_t BigEndian32(const uint8_t* p) {
  return uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | uint32_t{p[3]};
}
uint16_t BigEndian16(const uint8_t* p) { return static_cast<uint16_t>(p[0] << 8 | p[1]); }

struct Header {
  uint32_t width = 0;
  uint32_t height = 0;
  int depth = 0;  // bits per sample
  int color = 0;  // color type 0, 2, 3, 4 or 6
  bool interlaced = false;
  int samples() const { return color == 2 ? 3 : color == 4 ? 2 : color == 6 ? 4 : 1; }
  int pixel_bits() const { return depth * samples(); }
  // Bytes per pixel for the filters (at least 1).
  size_t filter_bpp() const { return static_cast<size_t>(std::max(1, pixel_bits() / 8)); }
  size_t row_bytes(uint32_t w) const {
    return static_cast<size_t>((uint64_t{w} * static_cast<uint64_t>(pixel_bits()) + 7) / 8);
  }
};

// What the ancillary and palette chunks add.
struct Extras {
  uint8_t palette[256][3] = {};  // entries past num_palette stay black, as in libpng
  int num_palette = 0;
  bool has_trns = false;
  uint16_t trns_color[3] = {};  // gray (in [0]) or RGB sample values made transparent
  uint8_t trns_alpha[256];      // palette alpha; 255 past the tRNS entries
  Extras() { std::fill(trns_alpha, trns_alpha + 256, uint8_t{255}); }
};

std::string ValidateHeader(const Header& h) {
  if (h.width == 0 || h.height == 0 || h.width > 0x7FFFFFFFu || h.height > 0x7FFFFFFFu) {
    return "invalid PNG header (image size " + std::to_string(h.width) + "x" +
           std::to_string(h.height) + ")";
  }
  bool ok = false;
  switch (h.color) {
    case 0:
      ok = h.depth == 1 || h.depth == 2 || h.depth == 4 || h.depth == 8 || h.depth == 16;
      break;
    case 3:
      ok = h.depth == 1 || h.depth == 2 || h.depth == 4 || h.depth == 8;
      break;
    case 2:
    case 4:
    case 6:
      ok = h.depth == 8 || h.depth == 16;
      break;
    default:
      return "invalid PNG header (color type " + std::to_string(h.color) + ")";
  }
  if (!ok) {
    return "invalid PNG header (bit depth " + std::to_string(h.depth) + " with color type " +
           std::to_string(h.color) + ")";
  }
  if (uint64_t{h.width} * h.height > kMaxPngPixels) {
    return "PNG image too large (" + std::to_string(h.width) + "x" + std::to_string(h.height) +
           " pixels; at most 2^28 are accepted)";
  }
  return "";
}

// Undoes the filter of one row (n bytes after its filter byte) in place; prev is the unfiltered
// previous row of the same pass (zeros for the first). Returns false for an unknown filter.
bool Unfilter(int filter, uint8_t* row, const uint8_t* prev, size_t n, size_t bpp) {
  switch (filter) {
    case 0:
      return true;
    case 1:
      if (bpp == 1) {
        uint8_t a = 0;
        for (size_t i = 0; i < n; ++i) row[i] = a = static_cast<uint8_t>(row[i] + a);
      } else {
        for (size_t i = bpp; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + row[i - bpp]);
      }
      return true;
    case 2:
      for (size_t i = 0; i < n; ++i) row[i] = static_cast<uint8_t>(row[i] + prev[i]);
      return true;
    case 3:
      if (bpp == 1) {
        int a = 0;
        for (size_t i = 0; i < n; ++i) {
          a = static_cast<uint8_t>(row[i] + ((a + prev[i]) >> 1));
          row[i] = static_cast<uint8_t>(a);
        }
      } else {
        for (size_t i = 0; i < std::min(bpp, n); ++i) {
          row[i] = static_cast<uint8_t>(row[i] + (prev[i] >> 1));
        }
        for (size_t i = bpp; i < n; ++i) {
          row[i] = static_cast<uint8_t>(row[i] + ((row[i - bpp] + prev[i]) >> 1));
        }
      }
      return true;
    case 4:
      if (bpp == 1) {
        int a = 0;
        int c = 0;
        for (size_t i = 0; i < n; ++i) {
          const int b = prev[i];
          a = static_cast<uint8_t>(row[i] + PaethPredictor(a, b, c));
          row[i] = static_cast<uint8_t>(a);
          c = b;
        }
      } else {
        for (size_t i = 0; i < std::min(bpp, n); ++i) {
          row[i] = static_cast<uint8_t>(row[i] + prev[i]);
        }
        for (size_t i = bpp; i < n; ++i) {
          row[i] =
              static_cast<uint8_t>(row[i] + PaethPredictor(row[i - bpp], prev[i], prev[i - bpp]));
        }
      }
      return true;
    default:
      return false;
  }
}

// Sample x of a row packed at `depth` < 8 bits, most significant bits first.
inline int PackedSample(const uint8_t* row, uint32_t x, int depth) {
  const uint64_t bit = uint64_t{x} * static_cast<uint64_t>(depth);
  const int shift = 8 - depth - static_cast<int>(bit & 7);
  return (row[bit >> 3] >> shift) & ((1 << depth) - 1);
}

// Converts one unfiltered row of w pixels to the output layout (see DecodePng).
void ExpandRow(const Header& h, const Extras& x, const uint8_t* src, uint32_t w, uint8_t* dst) {
  const bool d16 = h.depth == 16;
  uint16_t* dst16 = reinterpret_cast<uint16_t*>(dst);
  switch (h.color) {
    case 0:
      if (h.depth == 8) {
        std::memcpy(dst, src, w);
      } else if (d16) {
        for (uint32_t i = 0; i < w; ++i) dst16[i] = BigEndian16(src + 2 * i);
      } else {
        const int scale = h.depth == 1 ? 255 : h.depth == 2 ? 85 : 17;
        for (uint32_t i = 0; i < w; ++i) {
          dst[i] = static_cast<uint8_t>(PackedSample(src, i, h.depth) * scale);
        }
      }
      break;
    case 2: {
      const int out_channels = x.has_trns ? 4 : 3;
      for (uint32_t i = 0; i < w; ++i) {
        if (d16) {
          const uint16_t r = BigEndian16(src + 6 * i);
          const uint16_t g = BigEndian16(src + 6 * i + 2);
          const uint16_t b = BigEndian16(src + 6 * i + 4);
          uint16_t* p = dst16 + out_channels * i;
          p[0] = b;
          p[1] = g;
          p[2] = r;
          if (x.has_trns) {
            const bool clear = r == x.trns_color[0] && g == x.trns_color[1] && b == x.trns_color[2];
            p[3] = clear ? 0 : 0xFFFF;
          }
        } else {
          const uint8_t r = src[3 * i];
          const uint8_t g = src[3 * i + 1];
          const uint8_t b = src[3 * i + 2];
          uint8_t* p = dst + out_channels * i;
          p[0] = b;
          p[1] = g;
          p[2] = r;
          if (x.has_trns) {
            // libpng compares the low bytes of the tRNS samples with 8-bit pixels.
            const bool clear = r == (x.trns_color[0] & 0xFF) && g == (x.trns_color[1] & 0xFF) &&
                               b == (x.trns_color[2] & 0xFF);
            p[3] = clear ? 0 : 255;
          }
        }
      }
      break;
    }
    case 3: {
      const int out_channels = x.has_trns ? 4 : 3;
      for (uint32_t i = 0; i < w; ++i) {
        const int index = h.depth == 8 ? src[i] : PackedSample(src, i, h.depth);
        uint8_t* p = dst + out_channels * i;
        p[0] = x.palette[index][2];
        p[1] = x.palette[index][1];
        p[2] = x.palette[index][0];
        if (x.has_trns) p[3] = x.trns_alpha[index];
      }
      break;
    }
    case 4:
      for (uint32_t i = 0; i < w; ++i) {
        if (d16) {
          const uint16_t g = BigEndian16(src + 4 * i);
          uint16_t* p = dst16 + 4 * i;
          p[0] = p[1] = p[2] = g;
          p[3] = BigEndian16(src + 4 * i + 2);
        } else {
          uint8_t* p = dst + 4 * i;
          p[0] = p[1] = p[2] = src[2 * i];
          p[3] = src[2 * i + 1];
        }
      }
      break;
    case 6:
      for (uint32_t i = 0; i < w; ++i) {
        if (d16) {
          uint16_t* p = dst16 + 4 * i;
          p[0] = BigEndian16(src + 8 * i + 4);
          p[1] = BigEndian16(src + 8 * i + 2);
          p[2] = BigEndian16(src + 8 * i);
          p[3] = BigEndian16(src + 8 * i + 6);
        } else {
          uint8_t* p = dst + 4 * i;
          p[0] = src[4 * i + 2];
          p[1] = src[4 * i + 1];
          p[2] = src[4 * i];
          p[3] = src[4 * i + 3];
        }
      }
      break;
    default:
      break;
  }
}

int OutputType(const Header& h, const Extras& x) {
  const int depth = h.depth == 16 ? CV_16U : CV_8U;
  switch (h.color) {
    case 2:
    case 3:
      return CV_MAKETYPE(depth, x.has_trns ? 4 : 3);
    case 4:
    case 6:
      return CV_MAKETYPE(depth, 4);
    default:
      return CV_MAKETYPE(depth, 1);
  }
}

// One Adam7 pass (or the whole image when not interlaced): origin and step in the image.
struct Pass {
  uint32_t x0, y0, dx, dy;
};
constexpr Pass kWholeImage = {0, 0, 1, 1};
constexpr Pass kAdam7[7] = {{0, 0, 8, 8}, {4, 0, 8, 8}, {0, 4, 4, 8}, {2, 0, 4, 4},
                            {0, 2, 2, 4}, {1, 0, 2, 2}, {0, 1, 1, 2}};

uint32_t PassExtent(uint32_t size, uint32_t origin, uint32_t step) {
  return size > origin ? (size - origin + step - 1) / step : 0;
}

bool IsLetter(uint8_t c) { return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z'); }

// Bytes of output per byte of deflate input can reach 1032 (a 258-byte match coded in two
// bits), never more: a smaller IDAT cannot hold the image.
constexpr uint64_t kMaxDeflateRatio = 1032;

cv::Mat Fail(std::string* error, std::string message) {
  *error = std::move(message);
  return cv::Mat();
}

}  // namespace

bool HasPngSignature(const uint8_t* data, size_t size) {
  return size >= 8 && std::memcmp(data, kSignature, 8) == 0;
}

cv::Mat DecodePng(const uint8_t* b, size_t size, std::string* error) {
  error->clear();
  if (!HasPngSignature(b, size)) return Fail(error, "not a PNG file (no PNG signature)");
  Header h;
  Extras x;
  bool have_header = false;
  bool have_palette = false;
  bool seen_idat = false;
  bool in_idat = false;                         // the last chunk was an IDAT
  bool idat_done = false;                       // IDAT chunks seen and another chunk after them
  std::vector<std::pair<size_t, size_t>> idat;  // (offset, length) of each IDAT's data
  uint64_t idat_bytes = 0;
  size_t pos = 8;
  while (true) {
    // A chunk: 4-byte length, 4-byte type, data, 4-byte CRC of type and data.
    if (size - pos < 12 || BigEndian32(b + pos) > size - pos - 12) {
      return Fail(error, "truncated PNG (the file ends inside a chunk at byte " +
                             std::to_string(pos) + ")");
    }
    const size_t length = BigEndian32(b + pos);
    const uint8_t* type = b + pos + 4;
    const uint8_t* data = b + pos + 8;
    if (Crc32(type, length + 4) != BigEndian32(data + length)) {
      return Fail(error,
                  "corrupt PNG (CRC mismatch in the chunk at byte " + std::to_string(pos) + ")");
    }
    const std::string where = " in the chunk at byte " + std::to_string(pos);
    if (!IsLetter(type[0]) || !IsLetter(type[1]) || !IsLetter(type[2]) || !IsLetter(type[3])) {
      return Fail(error, "corrupt PNG (invalid chunk type" + where + ")");
    }
    const std::string name(reinterpret_cast<const char*>(type), 4);
    if (!have_header && name != "IHDR") return Fail(error, "corrupt PNG (IHDR is not first)");
    const bool is_idat = name == "IDAT";
    if (in_idat && !is_idat) idat_done = true;
    in_idat = is_idat;
    if (name == "IHDR") {
      if (have_header) return Fail(error, "corrupt PNG (a second IHDR" + where + ")");
      if (length != 13) return Fail(error, "corrupt PNG (IHDR length is not 13)");
      h.width = BigEndian32(data);
      h.height = BigEndian32(data + 4);
      h.depth = data[8];
      h.color = data[9];
      if (data[10] != 0 || data[11] != 0 || data[12] > 1) {
        return Fail(error, "invalid PNG header (compression, filter or interlace method)");
      }
      h.interlaced = data[12] == 1;
      const std::string bad = ValidateHeader(h);
      if (!bad.empty()) return Fail(error, bad);
      have_header = true;
    } else if (name == "PLTE") {
      if (h.color == 3) {
        if (have_palette) return Fail(error, "corrupt PNG (a second PLTE" + where + ")");
        if (seen_idat) return Fail(error, "corrupt PNG (PLTE after the image data)");
        if (length == 0 || length % 3 != 0 || length > 768) {
          return Fail(error, "corrupt PNG (PLTE length " + std::to_string(length) + ")");
        }
        // Entries the bit depth cannot index are dropped, as libpng does.
        x.num_palette = std::min(static_cast<int>(length / 3), 1 << h.depth);
        for (int i = 0; i < x.num_palette; ++i) {
          for (int c = 0; c < 3; ++c) x.palette[i][c] = data[3 * i + c];
        }
        have_palette = true;
      }  // a suggested palette of an RGB image, or one in a gray image: ignored like libpng
    } else if (name == "tRNS") {
      // Like libpng, a misplaced, repeated or malformed tRNS is ignored.
      if (!seen_idat && !x.has_trns) {
        if (h.color == 0 && length == 2) {
          x.trns_color[0] = BigEndian16(data);
          x.has_trns = true;
        } else if (h.color == 2 && length == 6) {
          for (int c = 0; c < 3; ++c) x.trns_color[c] = BigEndian16(data + 2 * c);
          x.has_trns = true;
        } else if (h.color == 3 && have_palette && length >= 1 &&
                   length <= static_cast<size_t>(x.num_palette)) {
          std::memcpy(x.trns_alpha, data, length);
          x.has_trns = true;
        }
      }
    } else if (is_idat) {
      if (idat_done) return Fail(error, "corrupt PNG (IDAT chunks are not consecutive)");
      seen_idat = true;
      if (length > 0) idat.emplace_back(static_cast<size_t>(data - b), length);
      idat_bytes += length;
    } else if (name == "IEND") {
      break;
    } else if (!(type[0] & 0x20)) {
      return Fail(error, "unsupported PNG (unknown critical chunk '" + name + "')");
    }
    pos += 12 + length;
  }
  if (h.color == 3 && !have_palette) return Fail(error, "corrupt PNG (palette image without PLTE)");
  if (h.color == 0) x.has_trns = false;  // a gray image keeps one channel (OpenCV strips alpha)
  if (idat_bytes == 0) return Fail(error, "corrupt PNG (no image data)");

  const Pass* passes = h.interlaced ? kAdam7 : &kWholeImage;
  const int num_passes = h.interlaced ? 7 : 1;
  uint64_t raw_size = 0;
  size_t max_row = 0;
  for (int p = 0; p < num_passes; ++p) {
    const uint32_t w = PassExtent(h.width, passes[p].x0, passes[p].dx);
    const uint32_t rows = PassExtent(h.height, passes[p].y0, passes[p].dy);
    if (w == 0 || rows == 0) continue;
    raw_size += uint64_t{rows} * (1 + h.row_bytes(w));
    max_row = std::max(max_row, h.row_bytes(w));
  }
  if (raw_size > kMaxDeflateRatio * idat_bytes) {
    return Fail(error, "corrupt PNG (" + std::to_string(idat_bytes) +
                           " bytes of image data cannot hold a " + std::to_string(h.width) + "x" +
                           std::to_string(h.height) + " image)");
  }

  // The zlib stream, joined when it spans several IDAT chunks.
  std::vector<uint8_t> joined;
  const uint8_t* stream = b + idat.front().first;
  if (idat.size() > 1) {
    joined.resize(static_cast<size_t>(idat_bytes));
    size_t at = 0;
    for (const auto& [offset, length] : idat) {
      std::memcpy(joined.data() + at, b + offset, length);
      at += length;
    }
    stream = joined.data();
  }
  std::unique_ptr<uint8_t[]> raw(new uint8_t[static_cast<size_t>(raw_size)]);
  const std::string inflate_error = ZlibInflate(stream, static_cast<size_t>(idat_bytes), raw.get(),
                                                static_cast<size_t>(raw_size));
  if (!inflate_error.empty()) {
    return Fail(error, "corrupt PNG image data (" + inflate_error + ")");
  }

  cv::Mat image(static_cast<int>(h.height), static_cast<int>(h.width), OutputType(h, x));
  const size_t elem = image.elemSize();
  const size_t bpp = h.filter_bpp();
  std::vector<uint8_t> zeros(max_row, 0);
  std::vector<uint8_t> expanded(h.interlaced ? elem * h.width : 0);
  uint8_t* row = raw.get();
  for (int p = 0; p < num_passes; ++p) {
    const Pass& pass = passes[p];
    const uint32_t w = PassExtent(h.width, pass.x0, pass.dx);
    const uint32_t rows = PassExtent(h.height, pass.y0, pass.dy);
    if (w == 0 || rows == 0) continue;
    const size_t n = h.row_bytes(w);
    const uint8_t* prev = zeros.data();
    for (uint32_t r = 0; r < rows; ++r) {
      const int filter = row[0];
      uint8_t* pixels = row + 1;
      if (!Unfilter(filter, pixels, prev, n, bpp)) {
        return Fail(error, "corrupt PNG (invalid filter type " + std::to_string(filter) +
                               " in row " + std::to_string(r) +
                               (h.interlaced ? " of pass " + std::to_string(p + 1) : "") + ")");
      }
      const uint32_t y = pass.y0 + r * pass.dy;
      if (!h.interlaced) {
        ExpandRow(h, x, pixels, w, image.ptr<uint8_t>(static_cast<int>(y)));
      } else {
        ExpandRow(h, x, pixels, w, expanded.data());
        uint8_t* out = image.ptr<uint8_t>(static_cast<int>(y));
        for (uint32_t i = 0; i < w; ++i) {
          std::memcpy(out + (pass.x0 + i * pass.dx) * elem, expanded.data() + i * elem, elem);
        }
      }
      prev = pixels;
      row += 1 + n;
    }
  }
  return image;
}

}  // namespace stereovo
