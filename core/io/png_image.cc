#include "core/io/png_image.h"

#include <png.h>

#include <csetjmp>
#include <cstdio>
#include <cstring>
#include <new>
#include <stdexcept>
#include <vector>

#include "core/io/gray_image.h"

namespace stereovo {

namespace {

// libpng reports an error by calling OnError, which longjmps back to the setjmp of the function
// that called libpng. Only ReadInfo, StartImage, ReadImage and WriteImage call setjmp; they and the
// callbacks hold nothing with a destructor, so the jump skips no C++ cleanup. The C++ objects
// (the image, the row pointers, the output string) live in their callers, above the jump.

// What the callbacks share with the code that calls libpng: plain data.
struct Io {
  const uint8_t* data = nullptr;  // reading: the file
  size_t size = 0;
  size_t pos = 0;
  std::string* out = nullptr;  // writing: the file so far
  bool truncated = false;      // the reader asked for bytes past the end
  char message[256] = {};      // libpng's error text
  char warning[256] = {};      // its last warning, which often says what the error is about
};

void OnError(png_structp png, png_const_charp message) {
  Io* io = static_cast<Io*>(png_get_error_ptr(png));
  std::snprintf(io->message, sizeof(io->message), "%s", message);
  png_longjmp(png, 1);
}

// Warnings are about problems libpng recovers from (a malformed ancillary chunk, extra image
// data): the image decodes as with libpng's defaults, and nothing is printed. Some come just
// before an error and name its cause ("Image width is zero in IHDR", then "Invalid IHDR data").
void OnWarning(png_structp png, png_const_charp message) {
  Io* io = static_cast<Io*>(png_get_error_ptr(png));
  std::snprintf(io->warning, sizeof(io->warning), "%s", message);
}

void ReadBytes(png_structp png, png_bytep out, size_t n) {
  Io* io = static_cast<Io*>(png_get_io_ptr(png));
  if (io->size - io->pos < n) {
    io->truncated = true;
    png_error(png, "the file ends early");
  }
  std::memcpy(out, io->data + io->pos, n);
  io->pos += n;
}

void WriteBytes(png_structp png, png_bytep data, size_t n) {
  Io* io = static_cast<Io*>(png_get_io_ptr(png));
  bool ok = true;
  try {
    io->out->append(reinterpret_cast<const char*>(data), n);
  } catch (const std::bad_alloc&) {
    ok = false;
  }
  if (!ok) png_error(png, "out of memory");
}

void Flush(png_structp) {}

struct Header {
  uint32_t width = 0;
  uint32_t height = 0;
  int file_bits = 0;  // bits per pixel in the file
  int channels = 0;   // of the decoded rows: 1, 3 (RGB) or 4 (RGB and a palette's tRNS alpha)
  int depth = 0;      // bits per decoded sample: 8 or 16
};

// Reads the chunks up to the image data.
bool ReadInfo(png_structp png, png_infop info, Header* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_info(png, info);
  header->width = png_get_image_width(png, info);
  header->height = png_get_image_height(png, info);
  header->file_bits = png_get_bit_depth(png, info) * png_get_channels(png, info);
  return true;
}

// Sets libpng's transforms (palette to RGB, gray of 1, 2 or 4 bits to 8, alpha channels
// dropped, 16-bit samples in host order) and allocates its row buffers.
bool StartImage(png_structp png, png_infop info, Header* header) {
  if (setjmp(png_jmpbuf(png))) return false;
  const int color = png_get_color_type(png, info);
  const int depth = png_get_bit_depth(png, info);
  if (color == PNG_COLOR_TYPE_PALETTE) png_set_palette_to_rgb(png);
  if (color == PNG_COLOR_TYPE_GRAY && depth < 8) png_set_expand_gray_1_2_4_to_8(png);
  if (color & PNG_COLOR_MASK_ALPHA) png_set_strip_alpha(png);
  if (depth == 16) png_set_swap(png);
  png_set_interlace_handling(png);
  png_read_update_info(png, info);
  header->channels = png_get_channels(png, info);
  header->depth = png_get_bit_depth(png, info);
  return true;
}

// Decodes the image into rows[0, height) and reads the chunks after it, up to IEND.
bool ReadImage(png_structp png, png_infop info, png_bytepp rows) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_read_image(png, rows);
  png_read_end(png, info);
  return true;
}

bool WriteImage(png_structp png, png_infop info, const uint8_t* const* rows, uint32_t width,
                uint32_t height, bool bgr, int level) {
  if (setjmp(png_jmpbuf(png))) return false;
  png_set_compression_level(png, level);
  if (level == 0) png_set_filter(png, PNG_FILTER_TYPE_BASE, PNG_FILTER_NONE);
  png_set_IHDR(png, info, width, height, 8, bgr ? PNG_COLOR_TYPE_RGB : PNG_COLOR_TYPE_GRAY,
               PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_BASE, PNG_FILTER_TYPE_BASE);
  png_write_info(png, info);
  if (bgr) png_set_bgr(png);
  for (uint32_t y = 0; y < height; ++y) png_write_row(png, rows[y]);
  png_write_end(png, info);
  return true;
}

struct ReadStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~ReadStructs() { png_destroy_read_struct(&png, &info, nullptr); }
};

struct WriteStructs {
  png_structp png = nullptr;
  png_infop info = nullptr;
  ~WriteStructs() { png_destroy_write_struct(&png, &info); }
};

cv::Mat Fail(std::string* error, const Io& io) {
  if (io.truncated) {
    *error = "truncated PNG (the file ends at byte " + std::to_string(io.size) + ")";
  } else {
    *error = std::string("corrupt PNG (libpng: ") + (io.warning[0] ? io.warning : "") +
             (io.warning[0] ? "; " : "") + io.message + ")";
  }
  return cv::Mat();
}

}  // namespace

bool HasPngSignature(const uint8_t* data, size_t size) {
  return size >= 8 && png_sig_cmp(data, 0, 8) == 0;
}

cv::Mat DecodePngGray(const uint8_t* data, size_t size, std::string* error) {
  error->clear();
  Io io;
  io.data = data;
  io.size = size;
  ReadStructs s;
  s.png = png_create_read_struct(PNG_LIBPNG_VER_STRING, &io, OnError, OnWarning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) {
    *error = "cannot decode PNG (libpng: out of memory)";
    return cv::Mat();
  }
  png_set_read_fn(s.png, &io, ReadBytes);
  // A CRC mismatch in any chunk, ancillary ones included, is an error.
  png_set_crc_action(s.png, PNG_CRC_DEFAULT, PNG_CRC_ERROR_QUIT);
  png_set_user_limits(s.png, 0x7FFFFFFF, 0x7FFFFFFF);  // the size is checked below
  Header h;
  if (!ReadInfo(s.png, s.info, &h)) return Fail(error, io);
  if (uint64_t{h.width} * h.height > kMaxImagePixels) {
    *error = "PNG image too large (" + std::to_string(h.width) + "x" + std::to_string(h.height) +
             " pixels; at most 2^28 are accepted)";
    return cv::Mat();
  }
  // Deflate expands a byte to at most 1032: a smaller file cannot hold the image, which is
  // rejected before libpng allocates its rows and this function the pixels.
  const uint64_t row_bytes = (uint64_t{h.width} * static_cast<uint64_t>(h.file_bits) + 7) / 8;
  if (uint64_t{h.height} * (1 + row_bytes) > 1032 * uint64_t{size}) {
    *error = "corrupt PNG (" + std::to_string(size) + " bytes cannot hold a " +
             std::to_string(h.width) + "x" + std::to_string(h.height) + " image)";
    return cv::Mat();
  }
  if (!StartImage(s.png, s.info, &h)) return Fail(error, io);
  cv::Mat image(static_cast<int>(h.height), static_cast<int>(h.width),
                CV_MAKETYPE(h.depth == 16 ? CV_16U : CV_8U, h.channels));
  std::vector<png_bytep> rows(h.height);
  for (uint32_t y = 0; y < h.height; ++y) rows[y] = image.ptr(static_cast<int>(y));
  if (!ReadImage(s.png, s.info, rows.data())) return Fail(error, io);
  return ToGray8(image, ColorOrder::kRgb);
}

std::string EncodePng(const cv::Mat& image, int level) {
  if (image.empty() || (image.type() != CV_8UC1 && image.type() != CV_8UC3)) {
    throw std::invalid_argument("EncodePng needs a non-empty 8-bit gray or BGR image");
  }
  if (level < 0 || level > 9) {
    throw std::invalid_argument("PNG compression level must be within [0, 9], got " +
                                std::to_string(level));
  }
  std::string png;
  Io io;
  io.out = &png;
  WriteStructs s;
  s.png = png_create_write_struct(PNG_LIBPNG_VER_STRING, &io, OnError, OnWarning);
  if (s.png != nullptr) s.info = png_create_info_struct(s.png);
  if (s.info == nullptr) throw std::runtime_error("libpng: out of memory");
  png_set_write_fn(s.png, &io, WriteBytes, Flush);
  std::vector<const uint8_t*> rows(image.rows);
  for (int y = 0; y < image.rows; ++y) rows[y] = image.ptr(y);
  if (!WriteImage(s.png, s.info, rows.data(), static_cast<uint32_t>(image.cols),
                  static_cast<uint32_t>(image.rows), image.channels() == 3, level)) {
    throw std::runtime_error(std::string("libpng: ") + io.message);
  }
  return png;
}

}  // namespace stereovo
