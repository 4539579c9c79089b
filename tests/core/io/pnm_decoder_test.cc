// DecodePnm against cv::imdecode(IMREAD_UNCHANGED) on binary PGM and PPM files of every sample
// size and several maxvals and header layouts; then broken files.
#include "core/io/pnm_decoder.h"

#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "png_test_util.h"

namespace stereovo {
namespace {

cv::Mat Decode(const std::string& file, std::string* error) {
  return DecodePnm(reinterpret_cast<const uint8_t*>(file.data()), file.size(), error);
}

cv::Mat OpenCvDecode(const std::string& file) {
  return cv::imdecode(std::vector<uchar>(file.begin(), file.end()), cv::IMREAD_UNCHANGED);
}

bool Identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

TEST(PnmDecoder, MatchesOpenCv) {
  std::mt19937 rng(1);
  const std::vector<std::string> headers = {"%c\n%d %d\n%d\n", "%c %d %d %d ",
                                            "%c\n# a comment\n%d\t%d\r%d\n",
                                            "%c\n#c1\n#c2\r%d\n#c3\n%d  %d\r"};
  int files = 0;
  for (char kind : {'5', '6'}) {
    for (int maxval : {1, 100, 255, 256, 1000, 65535}) {
      for (const std::string& format : headers) {
        for (const auto& [w, h] : {std::pair{1, 1}, {7, 3}, {64, 9}}) {
          char header[128];
          std::snprintf(header, sizeof(header), format.c_str(), kind, w, h, maxval);
          const size_t samples = static_cast<size_t>(w) * h * (kind == '6' ? 3 : 1);
          const std::string file = std::string("P") + header +
                                   test::RandomBytes(samples * (maxval > 255 ? 2 : 1), &rng) +
                                   (files % 2 ? "trailing bytes" : "");
          const cv::Mat expected = OpenCvDecode(file);
          ASSERT_FALSE(expected.empty()) << header;
          std::string error;
          const cv::Mat ours = Decode(file, &error);
          ASSERT_EQ(error, "") << header;
          ASSERT_TRUE(Identical(ours, expected)) << header;
          ++files;
        }
      }
    }
  }
  EXPECT_EQ(files, 2 * 6 * 4 * 3);
  // And the files OpenCV writes.
  for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3}) {
    cv::Mat image(5, 11, type);
    cv::randu(image, 0, 65536);
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(CV_MAT_CN(type) == 1 ? ".pgm" : ".ppm", image, buf));
    std::string error;
    const cv::Mat ours = Decode(std::string(buf.begin(), buf.end()), &error);
    ASSERT_EQ(error, "");
    EXPECT_TRUE(Identical(ours, image));
  }
}

std::string ErrorOf(const std::string& file) {
  std::string error;
  const cv::Mat image = Decode(file, &error);
  EXPECT_TRUE(image.empty());
  return error;
}

TEST(PnmDecoder, RejectsBrokenFiles) {
  EXPECT_EQ(ErrorOf("P5\n10 10\n255\n"), "truncated PGM (0 bytes of pixels, 100 needed)");
  EXPECT_EQ(ErrorOf("P6\n2 1\n255\nabcde"), "truncated PPM (5 bytes of pixels, 6 needed)");
  EXPECT_EQ(ErrorOf("P5\n2 1\n256\nabc"), "truncated PGM (3 bytes of pixels, 4 needed)");
  EXPECT_EQ(ErrorOf("P5\n0 10\n255\n"), "corrupt PGM (size 0x10, maxval 255)");
  EXPECT_EQ(ErrorOf("P5\n1 1\n0\nx"), "corrupt PGM (size 1x1, maxval 0)");
  EXPECT_EQ(ErrorOf("P5\n1 1\n65536\nxx"), "corrupt PGM (size 1x1, maxval 65536)");
  EXPECT_EQ(ErrorOf("P5\n1 x\n255\n"), "corrupt PGM (unexpected byte 120 in the header)");
  EXPECT_EQ(ErrorOf("P5\n1 99999999999\n255\n"), "corrupt PGM (number too large in the header)");
  EXPECT_EQ(ErrorOf("P5\n1 1\n255"), "truncated PGM (0 bytes of pixels, 1 needed)");
  EXPECT_EQ(ErrorOf("P5\n1 1"), "corrupt PGM (truncated header)");
  EXPECT_EQ(ErrorOf("P5\n1 # comment"), "corrupt PGM (truncated header)");
  EXPECT_EQ(ErrorOf("P5\n65536 65536\n255\n"),
            "PGM image too large (65536x65536 pixels; at most 2^28 are accepted)");
  EXPECT_EQ(ErrorOf("P2\n1 1\n255\n0\n"),
            "unsupported PNM type P2 (only binary PGM P5 and PPM P6 are read)");
  EXPECT_EQ(ErrorOf("P7\n"), "not a binary PGM or PPM file");
  EXPECT_EQ(ErrorOf(""), "not a binary PGM or PPM file");
  // Every prefix of a good file is an error.
  std::mt19937 rng(2);
  const std::string good = "P6\n# c\n4 3\n65535\n" + test::RandomBytes(4 * 3 * 3 * 2, &rng);
  std::string error;
  EXPECT_FALSE(Decode(good, &error).empty()) << error;
  for (size_t n = 0; n < good.size(); ++n) EXPECT_NE(ErrorOf(good.substr(0, n)), "") << n;
}

}  // namespace
}  // namespace stereovo
