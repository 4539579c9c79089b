// EncodePng: files that libpng (cv::imdecode) and DecodePng read back to the same pixels, the
// same filtered rows as libpng's own filter heuristic, and sizes like zlib's Huffman-only mode
// for camera images and like its run-length mode for plots.
#include "core/io/png_encoder.h"

#include <zlib.h>

#include <cmath>
#include <cstring>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/eval/trajectory_plot.h"
#include "core/io/png_decoder.h"
#include "png_test_util.h"

namespace stereovo {
namespace {

cv::Mat Image(int type, cv::Size size, int content, std::mt19937* rng) {
  cv::Mat m(size, type);
  switch (content) {
    case 0:
      cv::randu(m, 0, 256);
      break;
    case 1:
    case 2:
      // A gradient, plain or with noise like the synthetic renderer's.
      for (int y = 0; y < m.rows; ++y) {
        uint8_t* row = m.ptr<uint8_t>(y);
        for (int i = 0; i < m.cols * m.channels(); ++i) {
          const int noise = content == 2 ? static_cast<int>((*rng)() % 9) - 4 : 0;
          row[i] = static_cast<uint8_t>(std::clamp((i / 3 + y) % 200 + 20 + noise, 0, 255));
        }
      }
      break;
    default:
      m.setTo(cv::Scalar::all((*rng)() % 256));
  }
  return m;
}

std::string Encode(const cv::Mat& m, int level) { return EncodePng(m, level); }

// The concatenated, inflated IDAT data of a PNG: the filter bytes and filtered rows.
std::string FilteredRows(const std::string& png, size_t raw_size) {
  std::string z;
  for (const auto& [at, type] : test::ChunkOffsets(png)) {
    if (type != "IDAT") continue;
    const uint8_t* p = reinterpret_cast<const uint8_t*>(png.data()) + at;
    const uint32_t length =
        uint32_t{p[0]} << 24 | uint32_t{p[1]} << 16 | uint32_t{p[2]} << 8 | p[3];
    z.append(png, at + 8, length);
  }
  std::string raw(raw_size, '\0');
  uLongf n = raw_size;
  EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(raw.data()), &n,
                       reinterpret_cast<const Bytef*>(z.data()), z.size()),
            Z_OK);
  EXPECT_EQ(n, raw_size);
  return raw;
}

TEST(PngEncoder, RoundTripsThroughLibpngAndDecodePng) {
  std::mt19937 rng(1);
  cv::setRNGSeed(1);
  const cv::Size sizes[] = {{1, 1}, {3, 1}, {1, 3}, {1, 1000}, {1241, 376}, {17, 5}};
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (const cv::Size& size : sizes) {
      for (int content = 0; content < 4; ++content) {
        const cv::Mat image = Image(type, size, content, &rng);
        for (int level = 0; level <= 9; ++level) {
          if (size.area() > 10000 && level > 1 && level != 9) continue;  // 1..9 are the same
          const std::string png = Encode(image, level);
          const cv::Mat by_libpng =
              cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
          ASSERT_EQ(by_libpng.type(), type);
          ASSERT_EQ(cv::norm(by_libpng, image, cv::NORM_INF), 0)
              << "size " << size << " content " << content << " level " << level;
          std::string error;
          const cv::Mat by_us =
              DecodePng(reinterpret_cast<const uint8_t*>(png.data()), png.size(), &error);
          ASSERT_EQ(error, "");
          ASSERT_EQ(cv::norm(by_us, image, cv::NORM_INF), 0);
        }
      }
    }
  }
}

TEST(PngEncoder, ChoosesTheFiltersLibpngChooses) {
  std::mt19937 rng(2);
  cv::setRNGSeed(2);
  int filters_seen[5] = {};
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (const cv::Size& size : {cv::Size(1, 1), cv::Size(5, 9), cv::Size(1241, 60)}) {
      for (int content = 0; content < 4; ++content) {
        const cv::Mat image = Image(type, size, content, &rng);
        std::vector<uchar> buf;
        ASSERT_TRUE(cv::imencode(".png", image, buf,
                                 {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                                  cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}));
        const size_t raw_size = image.rows * (1 + image.cols * image.elemSize());
        const std::string theirs = FilteredRows(std::string(buf.begin(), buf.end()), raw_size);
        const std::string ours = FilteredRows(Encode(image, 1), raw_size);
        ASSERT_EQ(ours, theirs) << "size " << size << " content " << content;
        for (int y = 0; y < image.rows; ++y) {
          ++filters_seen[static_cast<uint8_t>(ours[y * (1 + image.cols * image.elemSize())])];
        }
      }
    }
  }
  for (int f = 0; f < 5; ++f) EXPECT_GT(filters_seen[f], 0) << "filter " << f << " never chosen";
}

TEST(PngEncoder, LevelZeroStoresUnfilteredRows) {
  std::mt19937 rng(3);
  const cv::Mat image = Image(CV_8UC3, cv::Size(300, 200), 2, &rng);
  const std::string png = Encode(image, 0);
  const size_t row = 1 + 300 * 3;
  const std::string raw = FilteredRows(png, 200 * row);
  for (int y = 0; y < 200; ++y) {
    ASSERT_EQ(raw[y * row], 0);
    for (int x = 0; x < 300; ++x) {
      const cv::Vec3b bgr = image.at<cv::Vec3b>(y, x);
      ASSERT_EQ(static_cast<uint8_t>(raw[y * row + 1 + 3 * x]), bgr[2]);  // stored as RGB
      ASSERT_EQ(static_cast<uint8_t>(raw[y * row + 3 + 3 * x]), bgr[0]);
    }
  }
  EXPECT_GT(png.size(), 200 * row);
  EXPECT_LT(png.size(), 200 * row + 100);
}

TEST(PngEncoder, FileLayout) {
  std::mt19937 rng(4);
  const std::string png = Encode(Image(CV_8UC1, cv::Size(70, 30), 2, &rng), 1);
  const auto chunks = test::ChunkOffsets(png);
  ASSERT_EQ(chunks.size(), 3u);
  EXPECT_EQ(chunks[0].second, "IHDR");
  EXPECT_EQ(chunks[1].second, "IDAT");
  EXPECT_EQ(chunks[2].second, "IEND");
  EXPECT_EQ(png.substr(16, 13), std::string("\0\0\0\x46\0\0\0\x1e\x08\0\0\0\0", 13));
  const std::string rgb = Encode(Image(CV_8UC3, cv::Size(2, 2), 0, &rng), 1);
  EXPECT_EQ(rgb[25], 2);  // color type RGB
}

TEST(PngEncoder, AboutAsSmallAsLibpngHuffmanOnly) {
  std::mt19937 rng(5);
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat image = Image(type, cv::Size(1241, 376), 2, &rng);
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(".png", image, buf,
                             {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY,
                              cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY}));
    const double ours = static_cast<double>(Encode(image, 1).size());
    EXPECT_LT(ours, 1.02 * static_cast<double>(buf.size())) << ours << " vs " << buf.size();
  }
}

// A trajectory plot, mostly white: its filtered rows are mostly runs of zero bytes, which the
// matches of distance 1 shrink far below Huffman coding only, to about libpng's size with zlib's
// run-length mode.
TEST(PngEncoder, PlotsAboutAsSmallAsLibpngRle) {
  std::vector<Pose> gt, estimate;
  for (int i = 0; i < 500; ++i) {
    Pose pose = Pose::Identity();
    const double a = 0.01 * i;
    pose.translation() << 80.0 * std::sin(a), 0.0, 60.0 * (1.0 - std::cos(a)) + 0.1 * i;
    gt.push_back(pose);
    pose.translation() *= 1.0 + 0.0002 * i;
    estimate.push_back(pose);
  }
  const cv::Mat plot =
      RenderTrajectoryPlot(gt, {PlotSeries{"estimate", estimate, {}}}, TrajectoryPlotOptions());
  ASSERT_EQ(plot.type(), CV_8UC3);
  const std::string png = Encode(plot, 1);
  const cv::Mat by_libpng =
      cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  ASSERT_EQ(by_libpng.type(), CV_8UC3);
  EXPECT_EQ(cv::norm(by_libpng, plot, cv::NORM_INF), 0);
  std::string error;
  const cv::Mat by_us = DecodePng(reinterpret_cast<const uint8_t*>(png.data()), png.size(), &error);
  ASSERT_EQ(error, "");
  EXPECT_EQ(cv::norm(by_us, plot, cv::NORM_INF), 0);
  const auto libpng_size = [&](int strategy) {
    std::vector<uchar> buf;
    EXPECT_TRUE(cv::imencode(".png", plot, buf,
                             {cv::IMWRITE_PNG_COMPRESSION, 1, cv::IMWRITE_PNG_STRATEGY, strategy}));
    return static_cast<double>(buf.size());
  };
  const double ours = static_cast<double>(png.size());
  const double rle = libpng_size(cv::IMWRITE_PNG_STRATEGY_RLE);
  EXPECT_LT(ours, 1.02 * rle) << ours << " vs " << rle;
  EXPECT_LT(ours, 0.3 * libpng_size(cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY));
}

TEST(PngEncoder, RejectsWhatItCannotWrite) {
  EXPECT_THROW(EncodePng(cv::Mat(), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC4, cv::Scalar(0)), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), -1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 10), std::invalid_argument);
}

TEST(PngEncoder, NonContinuousImages) {
  std::mt19937 rng(6);
  const cv::Mat big = Image(CV_8UC3, cv::Size(50, 40), 0, &rng);
  const cv::Mat roi = big(cv::Rect(3, 5, 31, 17));
  ASSERT_FALSE(roi.isContinuous());
  const std::string png = Encode(roi, 1);
  const cv::Mat back =
      cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
  EXPECT_EQ(cv::norm(back, roi, cv::NORM_INF), 0);
}

}  // namespace
}  // namespace stereovo
