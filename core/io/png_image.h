#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// True when data[0, size) starts with the PNG signature.
bool HasPngSignature(const uint8_t* data, size_t size);

// Decodes the PNG file in data[0, size) with libpng to 8-bit gray (CV_8UC1), pixel for pixel as
// cv::imdecode(..., cv::IMREAD_UNCHANGED) followed by ToGray8 gives: every color type and bit
// depth, interlaced or not; gray samples of 1, 2 or 4 bits are scaled to 8 bits
// (v * 255 / (2^depth - 1)), palette indices past the palette give black, 16-bit samples and
// color are converted by ToGray8, and transparency (alpha channel, tRNS) is ignored. The chunks
// up to IEND must be complete and have correct CRCs (ancillary ones too); what libpng only warns
// about (a malformed ancillary chunk, image data past the last row) is decoded as libpng does.
// At most kMaxImagePixels pixels. On failure returns an empty Mat and sets *error to
// "truncated PNG (...)" or "corrupt PNG (libpng: <libpng's reason>)".
cv::Mat DecodePngGray(const uint8_t* data, size_t size, std::string* error);

// The bytes of a PNG file holding an 8-bit gray (CV_8UC1) or BGR (CV_8UC3, stored as RGB)
// image, written by libpng; decoding gives back the same pixels. `level` is zlib's compression
// level: 0 stores the rows unfiltered and uncompressed; 1 (fastest) to 9 (smallest) filter each
// row with libpng's heuristic and deflate the result (libpng's default strategy). Throws
// std::invalid_argument for another type, an empty image or a level outside [0, 9], and
// std::runtime_error when libpng fails.
std::string EncodePng(const cv::Mat& image, int level);

}  // namespace stereovo
