// ReadGrayImage gives exactly the pixels of the OpenCV pipeline the project used first
// (test::OpenCvGray: cv::imdecode with IMREAD_UNCHANGED, 16 bits to 8 with convertTo(CV_8U,
// 1 / 256.), BGR/BGRA to gray with cvtColor) on PNG files of every color type and bit depth and
// on PGM/PPM files, and those of cv::imread(IMREAD_GRAYSCALE) on JPEG files; the format comes
// from the first bytes, not the name; errors name the file.
#include "core/io/gray_image.h"

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

void ExpectSameGray(const std::string& bytes, const std::string& path, const std::string& what) {
  test::WriteFileBytes(path, bytes);
  const cv::Mat expected = test::OpenCvGray(bytes);
  ASSERT_FALSE(expected.empty()) << what;
  const cv::Mat ours = ReadGrayImage(path);
  ASSERT_EQ(ours.type(), CV_8UC1) << what;
  ASSERT_TRUE(test::SamePixels(ours, expected)) << what;
}

TEST(ReadGrayImage, SamePixelsAsTheOpenCvPipeline) {
  test::TempDir dir;
  std::mt19937 rng(1);
  cv::setRNGSeed(1);
  int files = 0;
  // Files OpenCV writes: every depth and channel count; random and smooth content, the full
  // 16-bit range (so that v / 256 lands on halves: round half to even).
  for (int type : {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4, CV_16UC4}) {
    for (const cv::Size& size : {cv::Size(1, 1), cv::Size(3, 5), cv::Size(1241, 30)}) {
      for (int content = 0; content < 3; ++content) {
        cv::Mat image(size, type);
        if (content == 0) {
          cv::randu(image, 0, CV_MAT_DEPTH(type) == CV_16U ? 65536 : 256);
        } else {
          // Every 16-bit value in turn (and its 8-bit truncation).
          for (int y = 0; y < image.rows; ++y) {
            for (int i = 0; i < image.cols * image.channels(); ++i) {
              const int v = (y * image.cols * image.channels() + i) * (content == 1 ? 1 : 127);
              if (CV_MAT_DEPTH(type) == CV_16U) {
                image.ptr<uint16_t>(y)[i] = static_cast<uint16_t>(v);
              } else {
                image.ptr<uint8_t>(y)[i] = static_cast<uint8_t>(v);
              }
            }
          }
        }
        std::vector<uchar> buf;
        ASSERT_TRUE(cv::imencode(".png", image, buf));
        ExpectSameGray(std::string(buf.begin(), buf.end()), dir / "a.png",
                       "type " + std::to_string(type));
        ++files;
      }
    }
  }
  // Hand-made PNGs: palettes, tRNS, low bit depths, gray + alpha, interlacing.
  const std::vector<std::pair<int, std::vector<int>>> combos = {
      {0, {1, 2, 4, 8, 16}}, {2, {8, 16}}, {3, {1, 2, 4, 8}}, {4, {8, 16}}, {6, {8, 16}}};
  for (const auto& [color, depths] : combos) {
    for (int depth : depths) {
      for (bool interlaced : {false, true}) {
        test::PngSpec s;
        s.width = 29;
        s.height = 13;
        s.depth = depth;
        s.color = color;
        s.interlaced = interlaced;
        if (color == 3) {
          s.palette = test::RandomBytes(3 * std::max(1, (1 << depth) - 1), &rng);
          s.trns = "\x10\x80";
        }
        if (color == 2) s.trns = std::string("\0\1\0\0\0\1", 6);
        ExpectSameGray(test::BuildPng(s, &rng, color == 2 ? 0x01 : 0xFF), dir / "b.png",
                       "color " + std::to_string(color) + " depth " + std::to_string(depth));
        ++files;
      }
    }
  }
  // PGM and PPM.
  for (const char* header :
       {"P5\n31 7\n255\n", "P5\n31 7\n65535\n", "P6\n31 7\n255\n", "P6\n31 7\n4095\n"}) {
    const std::string h = header;
    const size_t samples =
        31 * 7 * (h[1] == '6' ? 3 : 1) * (h.find("\n255\n") != std::string::npos ? 1 : 2);
    ExpectSameGray(h + test::RandomBytes(samples, &rng), dir / "c.pgm", header);
    ++files;
  }
  EXPECT_EQ(files, 6 * 3 * 3 + 15 * 2 + 4);
}

TEST(ReadGrayImage, JpegAsImreadGrayscale) {
  test::TempDir dir;
  cv::setRNGSeed(2);
  for (int type : {CV_8UC1, CV_8UC3}) {
    cv::Mat image(37, 53, type);
    cv::randu(image, 0, 256);
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(".jpg", image, buf, {cv::IMWRITE_JPEG_QUALITY, 90}));
    test::WriteFileBytes(dir / "a.jpg", std::string(buf.begin(), buf.end()));
    const cv::Mat ours = ReadGrayImage(dir / "a.jpg");
    ASSERT_EQ(ours.type(), CV_8UC1);
    EXPECT_TRUE(test::SamePixels(ours, cv::imread(dir / "a.jpg", cv::IMREAD_GRAYSCALE)));
  }
}

TEST(ReadGrayImage, FormatComesFromTheBytesNotTheName) {
  test::TempDir dir;
  cv::Mat image(20, 30, CV_8UC1);
  cv::randu(image, 0, 256);
  std::vector<uchar> png, jpeg;
  ASSERT_TRUE(cv::imencode(".png", image, png));
  ASSERT_TRUE(cv::imencode(".jpg", image, jpeg));
  test::WriteFileBytes(dir / "jpeg.png", std::string(jpeg.begin(), jpeg.end()));
  test::WriteFileBytes(dir / "png.jpg", std::string(png.begin(), png.end()));
  EXPECT_TRUE(test::SamePixels(ReadGrayImage(dir / "png.jpg"), image));
  EXPECT_TRUE(
      test::SamePixels(ReadGrayImage(dir / "jpeg.png"), cv::imdecode(jpeg, cv::IMREAD_GRAYSCALE)));
}

TEST(ToGray8, SixteenBitsRoundHalfToEven) {
  const cv::Mat wide = (cv::Mat_<uint16_t>(1, 8) << 0, 127, 128, 129, 384, 640, 65407, 65535);
  const cv::Mat gray = ToGray8(wide, ColorOrder::kBgr);
  ASSERT_EQ(gray.type(), CV_8UC1);
  const std::vector<int> expected = {0, 0, 0, 1, 2, 2, 255, 255};  // 0.5 -> 0, 2.5 -> 2, ...
  for (int i = 0; i < 8; ++i) EXPECT_EQ(gray.at<uint8_t>(0, i), expected[i]) << i;
  // Color channels are converted one by one first, then weighted like cv::COLOR_BGR2GRAY.
  const cv::Mat bgr(1, 1, CV_16UC3, cv::Scalar(640, 384, 65535));
  const cv::Mat rgb(1, 1, CV_16UC3, cv::Scalar(65535, 384, 640));
  const cv::Mat expected_gray(1, 1, CV_8UC3, cv::Scalar(2, 2, 255));
  cv::Mat reference;
  cv::cvtColor(expected_gray, reference, cv::COLOR_BGR2GRAY);
  EXPECT_TRUE(test::SamePixels(ToGray8(bgr, ColorOrder::kBgr), reference));
  EXPECT_TRUE(test::SamePixels(ToGray8(rgb, ColorOrder::kRgb), reference));
}

std::string ErrorOf(const std::string& path) {
  try {
    ReadGrayImage(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ReadGrayImage, ErrorsNameTheFile) {
  test::TempDir dir;
  EXPECT_EQ(ErrorOf(dir / "missing.png"), (dir / "missing.png") + ": image file is missing");
  test::WriteFileBytes(dir / "empty.png", "");
  EXPECT_EQ(ErrorOf(dir / "empty.png"), (dir / "empty.png") + ": image file is empty (0 bytes)");
  test::WriteFileBytes(dir / "a.png", "GIF89a");
  EXPECT_EQ(ErrorOf(dir / "a.png"),
            (dir / "a.png") + ": cannot decode image: not a PNG, JPEG, PGM or PPM file");
  test::WriteFileBytes(dir / "b.png", "P5\n10 10\n255\n");
  EXPECT_EQ(
      ErrorOf(dir / "b.png"),
      (dir / "b.png") + ": cannot decode image: truncated PGM (0 bytes of pixels, 100 needed)");
  test::WriteFileBytes(dir / "c.png", std::string("\x89PNG\r\n\x1a\n\0\0", 10));
  EXPECT_EQ(ErrorOf(dir / "c.png"),
            (dir / "c.png") + ": cannot decode image: truncated PNG (the file ends at byte 10)");
  test::WriteFileBytes(dir / "d.jpg", "\xFF\xD8\xFF\xE0");
  EXPECT_EQ(ErrorOf(dir / "d.jpg"),
            (dir / "d.jpg") +
                ": cannot decode image: corrupt JPEG (no image: the file ends early or holds only "
                "tables)");
  cv::Mat noise(64, 64, CV_8UC1);
  cv::randu(noise, 0, 256);
  std::vector<uchar> jpeg;
  ASSERT_TRUE(cv::imencode(".jpg", noise, jpeg));
  test::WriteFileBytes(dir / "e.jpg", std::string(jpeg.begin(), jpeg.begin() + jpeg.size() / 2));
  EXPECT_EQ(ErrorOf(dir / "e.jpg"), (dir / "e.jpg") +
                                        ": cannot decode image: corrupt JPEG "
                                        "(libjpeg-turbo: Premature end of JPEG file)");
}

}  // namespace
}  // namespace stereovo
