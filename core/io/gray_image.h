#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// Images with more pixels than this are rejected before their pixels are allocated.
constexpr uint64_t kMaxImagePixels = uint64_t{1} << 28;

// Decodes one image file to 8-bit gray (CV_8UC1). The format is recognised by the first bytes,
// whatever the file's name: PNG (DecodePngGray: any color type and bit depth, through libpng),
// JPEG (DecodeJpegGray: the luma, through libjpeg-turbo) or binary PGM/PPM (DecodePnm). 16-bit
// samples and color are converted as ToGray8 says. Throws InputError naming the file when it is
// missing, empty or cannot be decoded; the message holds the decoder's reason.
cv::Mat ReadGrayImage(const std::string& path);

// The same on a file held in data[0, size): on failure returns an empty Mat and sets *error.
cv::Mat DecodeGrayImage(const uint8_t* data, size_t size, std::string* error);

// The channel order of a 3- or 4-channel image.
enum class ColorOrder { kBgr, kRgb };

// An 8- or 16-bit image of 1, 3 or 4 channels as 8-bit gray: 16-bit samples become
// round-half-even(v / 256) (cv::Mat::convertTo with scale 1 / 256, so 65535 saturates to 255),
// then color becomes gray with the weights of cv::COLOR_BGR2GRAY and alpha is dropped. An
// 8-bit gray image is returned as it is (not copied).
cv::Mat ToGray8(const cv::Mat& image, ColorOrder order);

}  // namespace stereovo
