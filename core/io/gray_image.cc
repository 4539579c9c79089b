#include "core/io/gray_image.h"

#include <filesystem>
#include <fstream>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "core/io/jpeg_image.h"
#include "core/io/png_image.h"
#include "core/io/pnm_decoder.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

cv::Mat ToGray8(const cv::Mat& image, ColorOrder order) {
  cv::Mat img = image;
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  const bool rgb = order == ColorOrder::kRgb;
  if (img.channels() == 3) {
    cv::cvtColor(img, img, rgb ? cv::COLOR_RGB2GRAY : cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, img, rgb ? cv::COLOR_RGBA2GRAY : cv::COLOR_BGRA2GRAY);
  }
  return img;
}

namespace {

cv::Mat DecodeByFormat(const uint8_t* data, size_t size, std::string* error) {
  if (HasPngSignature(data, size)) return DecodePngGray(data, size, error);
  if (HasJpegSignature(data, size)) return DecodeJpegGray(data, size, error);
  if (HasPnmSignature(data, size)) {
    const cv::Mat image = DecodePnm(data, size, error);
    return image.empty() ? image : ToGray8(image, ColorOrder::kBgr);
  }
  *error = "not a PNG, JPEG, PGM or PPM file";
  return cv::Mat();
}

}  // namespace

cv::Mat DecodeGrayImage(const uint8_t* data, size_t size, std::string* error) {
  error->clear();
  // A header within the pixel limit can still ask for more memory than there is (a 16-bit
  // RGBA PNG of 2^28 pixels needs 2 GiB): that is bad input too, not an internal error.
  try {
    return DecodeByFormat(data, size, error);
  } catch (const std::bad_alloc&) {
    *error = "not enough memory to decode the image";
  } catch (const cv::Exception& e) {
    *error = "cannot hold the decoded image: " + e.msg;
  }
  return cv::Mat();
}

cv::Mat ReadGrayImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowInputError(path, 0, "image file is missing");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowInputError(path, 0, "cannot read image file: " + ec.message());
  if (size == 0) ThrowInputError(path, 0, "image file is empty (0 bytes)");
  std::vector<uint8_t> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    ThrowInputError(path, 0, "cannot read image file");
  }
  std::string why;
  const cv::Mat image = DecodeGrayImage(bytes.data(), bytes.size(), &why);
  if (image.empty()) ThrowInputError(path, 0, "cannot decode image: " + why);
  return image;
}

}  // namespace stereovo
