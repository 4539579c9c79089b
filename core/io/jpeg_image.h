#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// True when data[0, size) starts like a JPEG file (an SOI marker and the next marker).
bool HasJpegSignature(const uint8_t* data, size_t size);

// Decodes the JPEG file in data[0, size) with libjpeg-turbo (its TurboJPEG API) to 8-bit gray
// (CV_8UC1): a gray file as stored, a color file as its luma (Y), which is what
// cv::imread(..., cv::IMREAD_GRAYSCALE) gives. Baseline and progressive files with any chroma
// subsampling are read; CMYK and YCCK files are rejected, and so is any file libjpeg warns
// about (corrupt data, a file that ends early, more progressive scans than
// libjpeg-turbo's limit). EXIF orientation is ignored: the pixels come as stored. At most
// kMaxImagePixels pixels. On failure returns an empty Mat and sets *error, e.g. "corrupt JPEG
// (libjpeg-turbo: ...)" with libjpeg-turbo's reason.
cv::Mat DecodeJpegGray(const uint8_t* data, size_t size, std::string* error);

}  // namespace stereovo
