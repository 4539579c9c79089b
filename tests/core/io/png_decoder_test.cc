// DecodePng against cv::imdecode(IMREAD_UNCHANGED) (libpng): on the files OpenCV writes (every
// depth, channel count, compression level and strategy), on hand-made files of every color
// type, bit depth, palette and tRNS case, interlaced or not, and on every image of the shared
// KITTI clip; then broken files, which must give an error and never crash.
#include "core/io/png_decoder.h"

#include <cstring>
#include <filesystem>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/io/png_paeth.h"
#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

cv::Mat Decode(const std::string& png, std::string* error) {
  return DecodePng(reinterpret_cast<const uint8_t*>(png.data()), png.size(), error);
}

cv::Mat OpenCvDecode(const std::string& png) {
  const test::QuietStderr quiet;  // libpng's warnings about the malformed tRNS chunks
  const std::vector<uchar> buf(png.begin(), png.end());
  return cv::imdecode(buf, cv::IMREAD_UNCHANGED);
}

// Same type, size and bytes.
::testing::AssertionResult Identical(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) {
    return ::testing::AssertionFailure()
           << "type/size " << a.type() << " " << a.cols << "x" << a.rows << " vs " << b.type()
           << " " << b.cols << "x" << b.rows;
  }
  const size_t row = a.cols * a.elemSize();
  for (int y = 0; y < a.rows; ++y) {
    if (std::memcmp(a.ptr(y), b.ptr(y), row) != 0) {
      return ::testing::AssertionFailure() << "pixels differ in row " << y;
    }
  }
  return ::testing::AssertionSuccess();
}

cv::Mat TestImage(int type, cv::Size size, int content, std::mt19937* rng) {
  cv::Mat m(size, type);
  const double max = CV_MAT_DEPTH(type) == CV_16U ? 65535.0 : 255.0;
  if (content == 0) {
    cv::randu(m, 0, max + 1);
  } else if (content == 1) {
    for (int y = 0; y < m.rows; ++y) {
      for (int x = 0; x < m.cols; ++x) {
        for (int c = 0; c < m.channels(); ++c) {
          const double v = std::fmod((x * 7 + y * 3 + c * 50) * max / 300.0, max + 1);
          if (CV_MAT_DEPTH(type) == CV_16U) {
            m.ptr<uint16_t>(y)[x * m.channels() + c] = static_cast<uint16_t>(v);
          } else {
            m.ptr<uint8_t>(y)[x * m.channels() + c] = static_cast<uint8_t>(v);
          }
        }
      }
    }
  } else {
    m.setTo(cv::Scalar::all(static_cast<double>((*rng)() % static_cast<unsigned>(max + 1))));
  }
  return m;
}

TEST(PngDecoder, PaethPredictorIsTheSpecificationsOnEveryInput) {
  int wrong = 0;
  for (int a = 0; a < 256; ++a) {
    for (int b = 0; b < 256; ++b) {
      for (int c = 0; c < 256; ++c)
        wrong += PaethPredictor(a, b, c) != test::PaethPredictor(a, b, c);
    }
  }
  EXPECT_EQ(wrong, 0);
}

TEST(PngDecoder, MatchesOpenCvOnTheFilesItWrites) {
  std::mt19937 rng(1);
  cv::setRNGSeed(1);
  const int types[] = {CV_8UC1, CV_16UC1, CV_8UC3, CV_16UC3, CV_8UC4, CV_16UC4};
  const cv::Size sizes[] = {{1, 1}, {3, 1}, {1, 3}, {3, 7}, {1241, 2}, {37, 19}, {64, 64}};
  const int strategies[] = {cv::IMWRITE_PNG_STRATEGY_DEFAULT, cv::IMWRITE_PNG_STRATEGY_FILTERED,
                            cv::IMWRITE_PNG_STRATEGY_HUFFMAN_ONLY, cv::IMWRITE_PNG_STRATEGY_RLE,
                            cv::IMWRITE_PNG_STRATEGY_FIXED};
  int files = 0;
  for (int type : types) {
    for (const cv::Size& size : sizes) {
      for (int content = 0; content < 3; ++content) {
        const cv::Mat image = TestImage(type, size, content, &rng);
        for (int level = 0; level <= 9; ++level) {
          for (int strategy : strategies) {
            std::vector<uchar> buf;
            ASSERT_TRUE(cv::imencode(
                ".png", image, buf,
                {cv::IMWRITE_PNG_COMPRESSION, level, cv::IMWRITE_PNG_STRATEGY, strategy}));
            const std::string png(buf.begin(), buf.end());
            std::string error;
            const cv::Mat ours = Decode(png, &error);
            ASSERT_EQ(error, "");
            ASSERT_TRUE(Identical(ours, OpenCvDecode(png)))
                << "type " << type << " size " << size << " level " << level;
            ASSERT_TRUE(Identical(ours, image));
            ++files;
          }
        }
      }
    }
  }
  EXPECT_EQ(files, 6 * 7 * 3 * 10 * 5);
  // 1-bit gray (IMWRITE_PNG_BILEVEL).
  for (const cv::Size& size : sizes) {
    cv::Mat image(size, CV_8UC1);
    cv::randu(image, 0, 2);
    image *= 255;
    std::vector<uchar> buf;
    ASSERT_TRUE(cv::imencode(".png", image, buf, {cv::IMWRITE_PNG_BILEVEL, 1}));
    const std::string png(buf.begin(), buf.end());
    std::string error;
    ASSERT_TRUE(Identical(Decode(png, &error), OpenCvDecode(png))) << error;
  }
}

// Every color type and bit depth, palettes of every size, tRNS chunks (valid, for colors that
// occur, and malformed ones libpng ignores), interlacing, split IDATs and zlib levels.
TEST(PngDecoder, MatchesLibpngOnHandMadeFiles) {
  std::mt19937 rng(2);
  const std::vector<std::pair<int, std::vector<int>>> combos = {
      {0, {1, 2, 4, 8, 16}}, {2, {8, 16}}, {3, {1, 2, 4, 8}}, {4, {8, 16}}, {6, {8, 16}}};
  const std::pair<uint32_t, uint32_t> sizes[] = {{1, 1},   {1, 9},   {9, 1}, {5, 3},
                                                 {13, 11}, {33, 17}, {8, 8}, {100, 3}};
  int files = 0;
  for (const auto& [color, depths] : combos) {
    for (int depth : depths) {
      for (bool interlaced : {false, true}) {
        for (const auto& [w, h] : sizes) {
          for (int variant = 0; variant < 4; ++variant) {
            test::PngSpec s;
            s.width = w;
            s.height = h;
            s.depth = depth;
            s.color = color;
            s.interlaced = interlaced;
            s.level = variant == 0 ? 0 : variant == 1 ? 1 : 9;
            s.idat_split = variant == 3 ? 7 : 0;
            uint8_t mask = variant >= 2 ? 0x01 : 0xFF;
            if (color == 3) {
              // A full palette, or a short one so that some indices point past it.
              const int entries = variant % 2 == 0 ? (1 << depth) : std::max(1, (1 << depth) - 3);
              s.palette = test::RandomBytes(3 * entries, &rng);
              if (variant >= 1)
                s.trns = test::RandomBytes(std::min(entries, 1 + variant * 3), &rng);
              if (variant == 3) s.trns = test::RandomBytes(entries + 1, &rng);  // too long
              mask = 0xFF;
            } else if (color == 0 && variant >= 1) {
              s.trns = variant == 3 ? std::string("\0\1\0", 3) : std::string("\0\1", 2);
            } else if (color == 2 && variant >= 1) {
              // Colors made of bytes 0 and 1 occur with mask 1: (1, 0, 1) or (257, 0, 257).
              s.trns = depth == 8 ? std::string("\0\1\0\0\0\1", 6) : std::string("\1\1\0\0\1\1", 6);
              if (variant == 1) s.trns = std::string("\0\1\0\0", 4);  // malformed: ignored
            }
            const std::string png = test::BuildPng(s, &rng, mask);
            const cv::Mat expected = OpenCvDecode(png);
            ASSERT_FALSE(expected.empty());
            std::string error;
            const cv::Mat ours = Decode(png, &error);
            ASSERT_EQ(error, "");
            ASSERT_TRUE(Identical(ours, expected))
                << "color " << color << " depth " << depth << " interlaced " << interlaced
                << " size " << w << "x" << h << " variant " << variant;
            ++files;
          }
        }
      }
    }
  }
  EXPECT_EQ(files, 15 * 2 * 8 * 4);
}

TEST(PngDecoder, TransparentColorsBecomeAlphaZero) {
  std::mt19937 rng(3);
  test::PngSpec s;
  s.width = 40;
  s.height = 10;
  s.color = 2;
  s.trns = std::string("\0\1\0\0\0\1", 6);
  std::string error;
  const cv::Mat image = Decode(test::BuildPng(s, &rng, 0x01), &error);
  ASSERT_EQ(image.type(), CV_8UC4);
  int clear = 0;
  for (int y = 0; y < image.rows; ++y) {
    for (int x = 0; x < image.cols; ++x) {
      const cv::Vec4b p = image.at<cv::Vec4b>(y, x);
      const bool match = p[0] == 1 && p[1] == 0 && p[2] == 1;
      EXPECT_EQ(p[3], match ? 0 : 255);
      clear += match;
    }
  }
  EXPECT_GT(clear, 10);  // 1 in 8 of the pixels
}

TEST(PngDecoder, EveryKittiImageMatchesImread) {
  const std::string seq = test::SharedDataDir() + "/kitti/sequences/06";
  STEREOVO_REQUIRE_SHARED_DATA(seq + "/image_0");
  STEREOVO_REQUIRE_SHARED_DATA(seq + "/image_1");
  int images = 0;
  for (const char* folder : {"/image_0", "/image_1"}) {
    for (const auto& entry : fs::directory_iterator(seq + folder)) {
      const std::string path = entry.path().string();
      const std::string png = test::ReadFileBytes(path);
      std::string error;
      const cv::Mat ours = Decode(png, &error);
      ASSERT_EQ(error, "") << path;
      ASSERT_TRUE(Identical(ours, cv::imread(path, cv::IMREAD_UNCHANGED))) << path;
      ++images;
    }
  }
  EXPECT_EQ(images, 2 * 51);
}

std::string SmallPng(std::mt19937* rng, int color = 0, int depth = 8, bool interlaced = false) {
  test::PngSpec s;
  s.width = 23;
  s.height = 9;
  s.color = color;
  s.depth = depth;
  s.interlaced = interlaced;
  if (color == 3) s.palette = test::RandomBytes(3 << depth, rng);
  return test::BuildPng(s, rng);
}

std::string ErrorOf(const std::string& png) {
  std::string error;
  const cv::Mat image = Decode(png, &error);
  EXPECT_TRUE(image.empty() || error.empty());
  return error;
}

// Replaces the IHDR field bytes at `offset` (0: width) and fixes its CRC.
std::string WithIhdr(std::string png, size_t offset, const std::string& bytes) {
  png.replace(16 + offset, bytes.size(), bytes);
  test::FixChunkCrc(8, &png);
  return png;
}

TEST(PngDecoder, ChunkErrorsNameTheByte) {
  std::mt19937 rng(4);
  const std::string png = SmallPng(&rng);
  const auto chunks = test::ChunkOffsets(png);  // IHDR tEXt IDAT IEND
  ASSERT_EQ(chunks[2].second, "IDAT");
  const size_t idat = chunks[2].first;
  EXPECT_EQ(ErrorOf(png.substr(0, idat + 20)),
            "truncated PNG (the file ends inside a chunk at byte " + std::to_string(idat) + ")");
  EXPECT_EQ(ErrorOf(png.substr(0, png.size() - 1)),
            "truncated PNG (the file ends inside a chunk at byte " +
                std::to_string(chunks.back().first) + ")");
  EXPECT_EQ(ErrorOf(png.substr(0, 8)), "truncated PNG (the file ends inside a chunk at byte 8)");
  std::string corrupt = png;
  corrupt[idat + 10] ^= 0x40;
  EXPECT_EQ(ErrorOf(corrupt),
            "corrupt PNG (CRC mismatch in the chunk at byte " + std::to_string(idat) + ")");
  EXPECT_EQ(ErrorOf(png.substr(1)), "not a PNG file (no PNG signature)");
  EXPECT_EQ(ErrorOf(""), "not a PNG file (no PNG signature)");
  // Bytes after IEND are ignored.
  std::string error;
  EXPECT_FALSE(Decode(png + "trailing", &error).empty()) << error;
}

TEST(PngDecoder, RejectsBadHeaders) {
  std::mt19937 rng(5);
  const std::string png = SmallPng(&rng);
  const std::string zero("\0\0\0\0", 4);
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, zero)), "invalid PNG header (image size 0x9)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 4, zero)), "invalid PNG header (image size 23x0)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, "\x80\0\0\1")).find("invalid PNG header (image size"), 0u);
  EXPECT_EQ(ErrorOf(WithIhdr(png, 8, "\3")), "invalid PNG header (bit depth 3 with color type 0)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 8, std::string("\x10\3", 2))),
            "invalid PNG header (bit depth 16 with color type 3)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 9, "\5")), "invalid PNG header (color type 5)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 9, "\2")).find("corrupt PNG image data"), 0u);  // wrong size
  for (size_t field : {10u, 11u}) {
    EXPECT_EQ(ErrorOf(WithIhdr(png, field, "\1")),
              "invalid PNG header (compression, filter or interlace method)");
  }
  EXPECT_EQ(ErrorOf(WithIhdr(png, 12, "\2")),
            "invalid PNG header (compression, filter or interlace method)");
  // 2^15 x 2^14 pixels: more than 2^28, rejected before any allocation.
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, std::string("\0\0\x80\0\0\0\x40\0", 8))),
            "PNG image too large (32768x16384 pixels; at most 2^28 are accepted)");
  // 2^14 x 2^14 is allowed, but this IDAT cannot hold it.
  EXPECT_NE(ErrorOf(WithIhdr(png, 0, std::string("\0\0\x40\0\0\0\x40\0", 8)))
                .find("cannot hold a 16384x16384 image"),
            std::string::npos);
}

TEST(PngDecoder, RejectsBadChunkStructure) {
  std::mt19937 rng(6);
  const std::string png = SmallPng(&rng);
  const auto chunks = test::ChunkOffsets(png);  // IHDR tEXt IDAT IEND
  ASSERT_EQ(chunks.size(), 4u);
  const std::string sig = png.substr(0, 8);
  const auto chunk = [&](int i) {
    const size_t end = i + 1 < static_cast<int>(chunks.size()) ? chunks[i + 1].first : png.size();
    return png.substr(chunks[i].first, end - chunks[i].first);
  };
  EXPECT_EQ(ErrorOf(sig + chunk(1) + chunk(0) + chunk(2) + chunk(3)),
            "corrupt PNG (IHDR is not first)");
  EXPECT_EQ(ErrorOf(sig + chunk(0) + chunk(0) + chunk(2) + chunk(3)).find("a second IHDR"), 13u);
  EXPECT_EQ(ErrorOf(sig + chunk(0) + chunk(1) + chunk(3)), "corrupt PNG (no image data)");
  std::string idat1, idat2;
  const std::string idat_data = chunk(2).substr(8, chunk(2).size() - 12);
  test::AppendChunk("IDAT", idat_data.substr(0, 10), &idat1);
  test::AppendChunk("IDAT", idat_data.substr(10), &idat2);
  std::string error;
  EXPECT_FALSE(Decode(sig + chunk(0) + idat1 + idat2 + chunk(3), &error).empty()) << error;
  EXPECT_EQ(ErrorOf(sig + chunk(0) + idat1 + chunk(1) + idat2 + chunk(3)),
            "corrupt PNG (IDAT chunks are not consecutive)");
  std::string critical;
  test::AppendChunk("ABCD", "x", &critical);
  EXPECT_EQ(ErrorOf(sig + chunk(0) + critical + chunk(2) + chunk(3)),
            "unsupported PNG (unknown critical chunk 'ABCD')");
  std::string bad_type;
  test::AppendChunk("ab1d", "x", &bad_type);
  EXPECT_EQ(ErrorOf(sig + chunk(0) + bad_type + chunk(2) + chunk(3)).find("invalid chunk type"),
            13u);
  std::string ancillary;
  test::AppendChunk("abCd", "anything", &ancillary);
  EXPECT_FALSE(Decode(sig + chunk(0) + ancillary + chunk(2) + chunk(3), &error).empty()) << error;
  // Without IEND the file is truncated.
  EXPECT_EQ(ErrorOf(sig + chunk(0) + chunk(2)).find("truncated PNG"), 0u);
}

TEST(PngDecoder, RejectsBadPalettesAndFilters) {
  std::mt19937 rng(7);
  test::PngSpec s;
  s.width = 10;
  s.height = 4;
  s.color = 3;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (palette image without PLTE)");
  s.palette = "abcd";
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (PLTE length 4)");
  s.palette = std::string(3 * 257, 'x');
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (PLTE length 771)");
  s.color = 0;
  s.palette.clear();
  s.filter = 5;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (invalid filter type 5 in row 0)");
  s.interlaced = true;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)),
            "corrupt PNG (invalid filter type 5 in row 0 of pass 1)");
}

TEST(PngDecoder, BadImageDataIsReported) {
  std::mt19937 rng(8);
  std::string png = SmallPng(&rng);
  const size_t idat = test::ChunkOffsets(png)[2].first;
  png[idat + 8 + 1] ^= 1;  // zlib header check
  test::FixChunkCrc(idat, &png);
  EXPECT_EQ(ErrorOf(png), "corrupt PNG image data (zlib header check failed)");
  png = SmallPng(&rng);
  const uint32_t length = static_cast<uint32_t>(test::ChunkOffsets(png)[3].first - idat - 12);
  png[idat + 8 + length - 1] ^= 1;  // Adler-32
  test::FixChunkCrc(idat, &png);
  EXPECT_EQ(ErrorOf(png), "corrupt PNG image data (Adler-32 mismatch)");
}

TEST(PngDecoder, TruncatedFilesNeverCrash) {
  std::mt19937 rng(9);
  std::vector<std::string> files = {SmallPng(&rng), SmallPng(&rng, 2, 16, true),
                                    SmallPng(&rng, 3, 4, true), SmallPng(&rng, 6, 8)};
  for (const std::string& png : files) {
    for (size_t n = 0; n < png.size(); ++n) {
      EXPECT_NE(ErrorOf(png.substr(0, n)), "") << n;
    }
  }
}

// Flipped bits anywhere in the image data (with the CRC fixed so that the zlib decoder sees
// them) or in IHDR: an error or an image of the declared size, never a crash.
TEST(PngDecoder, CorruptDataNeverCrashes) {
  std::mt19937 rng(10);
  int errors = 0;
  int trials = 0;
  for (int file = 0; file < 12; ++file) {
    const std::string png =
        SmallPng(&rng, file % 2 == 0 ? 0 : 6, file % 3 == 0 ? 16 : 8, file % 4 == 0);
    const auto chunks = test::ChunkOffsets(png);
    for (int trial = 0; trial < 300; ++trial, ++trials) {
      std::string bad = png;
      const bool header = trial % 10 == 0;
      const size_t at = header ? 8 : chunks[2].first;
      const size_t length = header ? 13 : chunks[3].first - chunks[2].first - 12;
      for (int f = 0; f < 1 + trial % 3; ++f) {
        bad[at + 8 + rng() % length] ^= static_cast<char>(1u << (rng() % 8));
      }
      test::FixChunkCrc(at, &bad);
      std::string error;
      const cv::Mat image = Decode(bad, &error);
      if (image.empty()) {
        EXPECT_NE(error, "");
        ++errors;
      }
    }
  }
  EXPECT_GT(errors, trials * 8 / 10);
}

}  // namespace
}  // namespace stereovo
