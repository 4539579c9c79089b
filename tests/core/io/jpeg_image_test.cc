// DecodeJpegGray against cv::imdecode(IMREAD_GRAYSCALE) (OpenCV's libjpeg) on gray and color
// files of several qualities, chroma subsamplings, progressive and with restart markers, and
// on JPEG copies of the shared KITTI clip; then CMYK, truncated and corrupted files, which must
// give an error and never crash.
#include "core/io/jpeg_image.h"

#include <turbojpeg.h>

#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

cv::Mat Decode(const std::string& jpeg, std::string* error) {
  return DecodeJpegGray(reinterpret_cast<const uint8_t*>(jpeg.data()), jpeg.size(), error);
}

std::string OpenCvJpeg(const cv::Mat& image, const std::vector<int>& params) {
  std::vector<uchar> buf;
  EXPECT_TRUE(cv::imencode(".jpg", image, buf, params));
  return std::string(buf.begin(), buf.end());
}

// A JPEG written by TurboJPEG from a BGR, gray or CMYK image, with the given subsampling.
std::string TurboJpeg(const cv::Mat& image, int pixel_format, int subsampling, int quality) {
  tjhandle handle = tjInitCompress();
  unsigned char* buf = nullptr;
  unsigned long size = 0;
  const int r = tjCompress2(handle, image.data, image.cols, 0, image.rows, pixel_format, &buf,
                            &size, subsampling, quality, 0);
  EXPECT_EQ(r, 0) << tjGetErrorStr2(handle);
  std::string jpeg(reinterpret_cast<const char*>(buf), size);
  tjFree(buf);
  tjDestroy(handle);
  return jpeg;
}

::testing::AssertionResult SameAsOpenCv(const std::string& jpeg) {
  const cv::Mat expected =
      cv::imdecode(std::vector<uchar>(jpeg.begin(), jpeg.end()), cv::IMREAD_GRAYSCALE);
  if (expected.empty()) return ::testing::AssertionFailure() << "OpenCV cannot decode the file";
  std::string error;
  const cv::Mat ours = Decode(jpeg, &error);
  if (ours.empty()) return ::testing::AssertionFailure() << "error: " << error;
  if (!test::SamePixels(ours, expected)) return ::testing::AssertionFailure() << "pixels differ";
  return ::testing::AssertionSuccess();
}

cv::Mat Noise(cv::Size size, int type) {
  cv::Mat m(size, type);
  cv::randu(m, 0, 256);
  cv::GaussianBlur(m, m, cv::Size(3, 3), 0.8);  // more like a photo: not all high frequencies
  return m;
}

TEST(JpegImage, MatchesOpenCvOnTheFilesItWrites) {
  cv::setRNGSeed(1);
  int files = 0;
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (const cv::Size& size :
         {cv::Size(1, 1), cv::Size(7, 3), cv::Size(17, 9), cv::Size(64, 64), cv::Size(1241, 20)}) {
      const cv::Mat image = Noise(size, type);
      for (int quality : {10, 50, 95, 100}) {
        for (int variant = 0; variant < 3; ++variant) {
          std::vector<int> params = {cv::IMWRITE_JPEG_QUALITY, quality};
          if (variant == 1) params.insert(params.end(), {cv::IMWRITE_JPEG_PROGRESSIVE, 1});
          if (variant == 2) {
            params.insert(params.end(),
                          {cv::IMWRITE_JPEG_OPTIMIZE, 1, cv::IMWRITE_JPEG_RST_INTERVAL, 3});
          }
          ASSERT_TRUE(SameAsOpenCv(OpenCvJpeg(image, params)))
              << "type " << type << " size " << size << " quality " << quality << " variant "
              << variant;
          ++files;
        }
      }
    }
  }
  EXPECT_EQ(files, 2 * 5 * 4 * 3);
}

TEST(JpegImage, EveryChromaSubsampling) {
  cv::setRNGSeed(2);
  const cv::Mat bgr = Noise(cv::Size(45, 29), CV_8UC3);
  for (int subsampling : {TJSAMP_444, TJSAMP_422, TJSAMP_420, TJSAMP_440, TJSAMP_411}) {
    EXPECT_TRUE(SameAsOpenCv(TurboJpeg(bgr, TJPF_BGR, subsampling, 90))) << subsampling;
  }
  EXPECT_TRUE(SameAsOpenCv(TurboJpeg(bgr, TJPF_BGR, TJSAMP_GRAY, 90)));
}

TEST(JpegImage, KittiImagesAsImreadGrayscale) {
  const std::string seq = test::SharedDataDir() + "/kitti/sequences/06";
  STEREOVO_REQUIRE_SHARED_DATA(seq + "/image_0");
  for (const char* name : {"/image_0/000000.png", "/image_1/000050.png"}) {
    const cv::Mat png = cv::imread(seq + name, cv::IMREAD_UNCHANGED);
    ASSERT_EQ(png.type(), CV_8UC1);
    EXPECT_TRUE(SameAsOpenCv(OpenCvJpeg(png, {cv::IMWRITE_JPEG_QUALITY, 95}))) << name;
  }
}

std::string ErrorOf(const std::string& jpeg) {
  std::string error;
  const cv::Mat image = Decode(jpeg, &error);
  EXPECT_TRUE(image.empty() != error.empty()) << error;
  return error;
}

TEST(JpegImage, RejectsCmyk) {
  const cv::Mat cmyk(8, 8, CV_8UC4, cv::Scalar(10, 20, 30, 40));
  EXPECT_EQ(ErrorOf(TurboJpeg(cmyk, TJPF_CMYK, TJSAMP_444, 90)),
            "unsupported JPEG (YCCK color space; gray, YCbCr and RGB files are read)");
}

TEST(JpegImage, TruncatedFilesAreErrors) {
  cv::setRNGSeed(3);
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (bool progressive : {false, true}) {
      const std::string jpeg = OpenCvJpeg(Noise(cv::Size(21, 13), type),
                                          {cv::IMWRITE_JPEG_PROGRESSIVE, progressive ? 1 : 0});
      std::string error;
      ASSERT_FALSE(Decode(jpeg, &error).empty()) << error;
      // Every prefix, down to the empty file; the last bytes are the EOI marker.
      for (size_t n = 0; n < jpeg.size(); ++n) {
        EXPECT_NE(ErrorOf(jpeg.substr(0, n)), "") << n << " of " << jpeg.size();
      }
      EXPECT_EQ(ErrorOf(jpeg.substr(0, jpeg.size() / 2)).rfind("corrupt JPEG (libjpeg-turbo: ", 0),
                0u);
    }
  }
}

// Flipped bits anywhere after the first marker: an error or an image of the declared size,
// never a crash.
TEST(JpegImage, CorruptDataNeverCrashes) {
  std::mt19937 rng(4);
  cv::setRNGSeed(4);
  int errors = 0;
  int trials = 0;
  for (int file = 0; file < 8; ++file) {
    const std::string jpeg =
        OpenCvJpeg(Noise(cv::Size(19 + file, 11), file % 2 ? CV_8UC3 : CV_8UC1),
                   {cv::IMWRITE_JPEG_PROGRESSIVE, file / 4, cv::IMWRITE_JPEG_QUALITY, 80});
    for (int trial = 0; trial < 300; ++trial, ++trials) {
      std::string bad = jpeg;
      for (int f = 0; f < 1 + trial % 3; ++f) {
        bad[2 + rng() % (bad.size() - 2)] ^= static_cast<char>(1u << (rng() % 8));
      }
      if (test::DecodeFailsCleanly(Decode, bad)) ++errors;
    }
  }
  EXPECT_GT(errors, trials / 10);
}

TEST(JpegImage, Signature) {
  const std::string jpeg = OpenCvJpeg(cv::Mat(2, 2, CV_8UC1, cv::Scalar(7)), {});
  EXPECT_TRUE(HasJpegSignature(reinterpret_cast<const uint8_t*>(jpeg.data()), jpeg.size()));
  EXPECT_FALSE(HasJpegSignature(reinterpret_cast<const uint8_t*>(jpeg.data()), 2));
  EXPECT_FALSE(HasJpegSignature(reinterpret_cast<const uint8_t*>("\x89PNG"), 4));
}

}  // namespace
}  // namespace stereovo
