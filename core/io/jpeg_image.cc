#include "core/io/jpeg_image.h"

#include <turbojpeg.h>

#include <memory>

#include "core/io/gray_image.h"

namespace stereovo {

namespace {

struct HandleDeleter {
  void operator()(void* handle) const { tjDestroy(handle); }
};
using Handle = std::unique_ptr<void, HandleDeleter>;

cv::Mat Fail(std::string* error, tjhandle handle) {
  *error = std::string("corrupt JPEG (libjpeg-turbo: ") + tjGetErrorStr2(handle) + ")";
  return cv::Mat();
}

}  // namespace

bool HasJpegSignature(const uint8_t* data, size_t size) {
  return size >= 3 && data[0] == 0xFF && data[1] == 0xD8 && data[2] == 0xFF;
}

cv::Mat DecodeJpegGray(const uint8_t* data, size_t size, std::string* error) {
  error->clear();
  const Handle handle(tjInitDecompress());
  if (!handle) {
    *error = std::string("cannot decode JPEG (libjpeg-turbo: ") + tjGetErrorStr2(nullptr) + ")";
    return cv::Mat();
  }
  int width = 0;
  int height = 0;
  int subsampling = 0;
  int colorspace = 0;
  if (tjDecompressHeader3(handle.get(), data, static_cast<unsigned long>(size), &width, &height,
                          &subsampling, &colorspace) != 0) {
    return Fail(error, handle.get());
  }
  if (width <= 0 || height <= 0) {
    *error = "corrupt JPEG (no image: the file ends early or holds only tables)";
    return cv::Mat();
  }
  if (colorspace == TJCS_CMYK || colorspace == TJCS_YCCK) {
    *error = std::string("unsupported JPEG (") + (colorspace == TJCS_CMYK ? "CMYK" : "YCCK") +
             " color space; gray, YCbCr and RGB files are read)";
    return cv::Mat();
  }
  if (static_cast<uint64_t>(width) * static_cast<uint64_t>(height) > kMaxImagePixels) {
    *error = "JPEG image too large (" + std::to_string(width) + "x" + std::to_string(height) +
             " pixels; at most 2^28 are accepted)";
    return cv::Mat();
  }
  cv::Mat image(height, width, CV_8UC1);
  // A warning (corrupt or missing data that libjpeg would fill in) stops the decoding as an
  // error; LIMITSCANS rejects files of absurdly many progressive scans, which decode for ever.
  if (tjDecompress2(handle.get(), data, static_cast<unsigned long>(size), image.data, width,
                    0 /* pitch: width */, height, TJPF_GRAY,
                    TJFLAG_STOPONWARNING | TJFLAG_LIMITSCANS) != 0) {
    return Fail(error, handle.get());
  }
  return image;
}

}  // namespace stereovo
