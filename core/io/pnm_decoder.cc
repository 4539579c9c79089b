#include "core/io/pnm_decoder.h"

#include <climits>
#include <string>
#include <utility>

#include "core/io/gray_image.h"

namespace stereovo {

namespace {

bool IsSpace(int c) {
  return c == ' ' || c == '\t' || c == '\n' || c == '\v' || c == '\f' || c == '\r';
}
bool IsDigit(int c) { return c >= '0' && c <= '9'; }

// Reads a decimal number after white space and comments, as OpenCV's reader does: the byte
// that ends the digits is consumed too. Returns false (and says why) on anything else.
bool ReadNumber(const uint8_t* b, size_t size, size_t* pos, long* value, std::string* error) {
  const auto next = [&](int* c) {
    if (*pos >= size) return false;
    *c = b[(*pos)++];
    return true;
  };
  int c = 0;
  if (!next(&c)) return *error = "truncated header", false;
  while (!IsDigit(c)) {
    if (c == '#') {
      do {
        if (!next(&c)) return *error = "truncated header", false;
      } while (c != '\n' && c != '\r');
      if (!next(&c)) return *error = "truncated header", false;
    } else if (IsSpace(c)) {
      while (IsSpace(c)) {
        if (!next(&c)) return *error = "truncated header", false;
      }
    } else {
      *error = "unexpected byte " + std::to_string(c) + " in the header";
      return false;
    }
  }
  long v = 0;
  do {
    v = 10 * v + (c - '0');
    if (v > INT_MAX) return *error = "number too large in the header", false;
    if (!next(&c)) break;  // a number at the very end: the pixels are missing anyway
  } while (IsDigit(c));
  *value = v;
  return true;
}

}  // namespace

bool HasPnmSignature(const uint8_t* b, size_t size) {
  return size >= 3 && b[0] == 'P' && (b[1] == '5' || b[1] == '6') && IsSpace(b[2]);
}

cv::Mat DecodePnm(const uint8_t* b, size_t size, std::string* error) {
  error->clear();
  if (!HasPnmSignature(b, size)) {
    *error = size >= 2 && b[0] == 'P' && b[1] >= '1' && b[1] <= '4'
                 ? std::string("unsupported PNM type P") + static_cast<char>(b[1]) +
                       " (only binary PGM P5 and PPM P6 are read)"
                 : "not a binary PGM or PPM file";
    return cv::Mat();
  }
  const bool color = b[1] == '6';
  const std::string kind = color ? "PPM" : "PGM";
  size_t pos = 2;
  long width = 0;
  long height = 0;
  long maxval = 0;
  std::string why;
  if (!ReadNumber(b, size, &pos, &width, &why) || !ReadNumber(b, size, &pos, &height, &why) ||
      !ReadNumber(b, size, &pos, &maxval, &why)) {
    *error = "corrupt " + kind + " (" + why + ")";
    return cv::Mat();
  }
  if (width <= 0 || height <= 0 || maxval <= 0 || maxval > 65535) {
    *error = "corrupt " + kind + " (size " + std::to_string(width) + "x" + std::to_string(height) +
             ", maxval " + std::to_string(maxval) + ")";
    return cv::Mat();
  }
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > kMaxImagePixels) {
    *error = kind + " image too large (" + std::to_string(width) + "x" + std::to_string(height) +
             " pixels; at most 2^28 are accepted)";
    return cv::Mat();
  }
  const int channels = color ? 3 : 1;
  const bool wide = maxval > 255;
  const size_t row_bytes = static_cast<size_t>(width) * channels * (wide ? 2 : 1);
  const uint64_t needed = uint64_t{row_bytes} * static_cast<uint64_t>(height);
  if (pos > size || size - pos < needed) {
    *error = "truncated " + kind + " (" + std::to_string(size > pos ? size - pos : 0) +
             " bytes of pixels, " + std::to_string(needed) + " needed)";
    return cv::Mat();
  }
  cv::Mat image(static_cast<int>(height), static_cast<int>(width),
                CV_MAKETYPE(wide ? CV_16U : CV_8U, channels));
  const uint8_t* src = b + pos;
  for (int y = 0; y < image.rows; ++y, src += row_bytes) {
    if (wide) {
      uint16_t* dst = image.ptr<uint16_t>(y);
      for (long i = 0; i < width * channels; ++i) {
        dst[i] = static_cast<uint16_t>(src[2 * i] << 8 | src[2 * i + 1]);
      }
    } else {
      uint8_t* dst = image.ptr<uint8_t>(y);
      for (long i = 0; i < width * channels; ++i) dst[i] = src[i];
    }
    if (color) {
      // RGB in the file, BGR in the image.
      for (long i = 0; i < width; ++i) {
        if (wide) {
          uint16_t* p = image.ptr<uint16_t>(y) + 3 * i;
          std::swap(p[0], p[2]);
        } else {
          uint8_t* p = image.ptr<uint8_t>(y) + 3 * i;
          std::swap(p[0], p[2]);
        }
      }
    }
  }
  return image;
}

}  // namespace stereovo
