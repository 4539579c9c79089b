#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// True when data[0, size) starts like a binary PGM or PPM file ("P5" or "P6" and a space).
bool HasPnmSignature(const uint8_t* data, size_t size);

// Decodes a binary PGM (P5) or PPM (P6) file to the image cv::imdecode(...,
// cv::IMREAD_UNCHANGED) gives (OpenCV 4.6): a maxval up to 255 gives CV_8UC1 or CV_8UC3, up to
// 65535 CV_16UC1 or CV_16UC3 (two bytes per sample, most significant first); color is returned
// in BGR order and samples as stored (not rescaled by the maxval). Header fields are separated
// by white space and '#' comments; one white-space byte ends the maxval. Bytes after the pixels
// are ignored. At most kMaxImagePixels pixels. On failure returns an empty Mat and sets *error.
cv::Mat DecodePnm(const uint8_t* data, size_t size, std::string* error);

}  // namespace stereovo
