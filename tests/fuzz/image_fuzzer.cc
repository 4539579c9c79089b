// libFuzzer target for the image decoding behind the sequence reader: ReadGrayImage on the input
// as a file (PNG through libpng, JPEG through libjpeg-turbo, PGM/PPM), and DecodeGrayImage on a
// copy with every PNG chunk's CRC recomputed, so that mutated chunk data gets past the CRC check
// into libpng's header, palette, zlib and filter code. Every input must give an 8-bit gray image
// or an error (InputError from ReadGrayImage), never a crash.
#include <zlib.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "core/io/gray_image.h"
#include "core/util/error.h"
#include "fuzz_support.h"

namespace {

void CheckImage(const cv::Mat& image) {
  if (image.empty() || image.type() != CV_8UC1 || image.rows <= 0 || image.cols <= 0) {
    __builtin_trap();
  }
}

// The input with the CRC of every complete chunk after the PNG signature recomputed.
std::vector<uint8_t> WithFixedCrcs(const uint8_t* data, size_t size) {
  std::vector<uint8_t> b(data, data + size);
  size_t pos = 8;
  while (size >= 8 && size - pos >= 12) {
    const uint32_t length = uint32_t{b[pos]} << 24 | uint32_t{b[pos + 1]} << 16 |
                            uint32_t{b[pos + 2]} << 8 | b[pos + 3];
    if (length > size - pos - 12) break;
    const uint32_t crc =
        static_cast<uint32_t>(crc32(crc32(0, nullptr, 0), &b[pos + 4], length + 4));
    for (int i = 0; i < 4; ++i) b[pos + 8 + length + i] = static_cast<uint8_t>(crc >> (24 - 8 * i));
    pos += 12 + length;
  }
  return b;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = stereovo::fuzz::WriteInput("image", ".img", data, size);
  try {
    CheckImage(stereovo::ReadGrayImage(path));
  } catch (const stereovo::InputError&) {
  }
  const std::vector<uint8_t> fixed = WithFixedCrcs(data, size);
  std::string error;
  const cv::Mat image = stereovo::DecodeGrayImage(fixed.data(), fixed.size(), &error);
  if (image.empty() == error.empty()) __builtin_trap();  // exactly one of image and error
  if (!image.empty()) CheckImage(image);
  return 0;
}
