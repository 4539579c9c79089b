#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// Images with more pixels than this are rejected before anything is allocated.
constexpr uint64_t kMaxPngPixels = uint64_t{1} << 28;

// True when data[0, size) starts with the PNG signature.
bool HasPngSignature(const uint8_t* data, size_t size);

// Decodes the PNG file in data[0, size) to the image cv::imdecode(..., cv::IMREAD_UNCHANGED)
// gives (OpenCV 4.6 with libpng), pixel for pixel:
//   gray (1, 2, 4 bits scaled to 8; 8; 16 bits)         CV_8UC1 or CV_16UC1
//   RGB (8, 16 bits)                                   CV_8UC3 or CV_16UC3, BGR order
//   palette (1, 2, 4, 8 bits)                          CV_8UC3, BGR order
//   gray + alpha (8, 16 bits)                          CV_8UC4 or CV_16UC4: gray, gray, gray, alpha
//   RGB + alpha (8, 16 bits)                           CV_8UC4 or CV_16UC4, BGRA order
// An RGB or palette image with a tRNS chunk becomes 4-channel with that transparency as alpha
// (a gray image keeps one channel). Palette indices past the palette give black, as in libpng.
// Adam7-interlaced images are decoded too.
//
// Every chunk up to IEND must be complete and have a correct CRC, IHDR must come first and be
// valid, the IDAT chunks must be consecutive and their zlib stream must hold exactly the image
// data (see ZlibInflate); unknown ancillary chunks are skipped, unknown critical ones rejected.
// On failure returns an empty Mat and sets *error to a short description such as
// "truncated PNG (the file ends inside a chunk at byte N)" or
// "corrupt PNG (CRC mismatch in the chunk at byte N)".
cv::Mat DecodePng(const uint8_t* data, size_t size, std::string* error);

}  // namespace stereovo
