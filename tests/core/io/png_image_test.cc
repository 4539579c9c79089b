// DecodePngGray against OpenCV's decoding (cv::imdecode with IMREAD_UNCHANGED, which is libpng,
// then the gray conversion of test::OpenCvGray): on the files OpenCV writes (every depth,
// channel count, compression level and strategy), on hand-made files of every color type, bit
// depth, palette and tRNS case, interlaced or not, and on every image of the shared KITTI clip;
// then broken files, which must give an error and never crash. EncodePng: files that OpenCV and
// DecodePngGray read back to the same pixels, at every level.
#include "core/io/png_image.h"

#include <zlib.h>

#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/eval/trajectory_plot.h"
#include "png_test_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

cv::Mat Decode(const std::string& png, std::string* error) {
  return DecodePngGray(reinterpret_cast<const uint8_t*>(png.data()), png.size(), error);
}

// Decodes with both and checks that they agree; returns our error ("" on success).
::testing::AssertionResult SameAsOpenCv(const std::string& png) {
  const cv::Mat expected = test::OpenCvGray(png);
  if (expected.empty()) return ::testing::AssertionFailure() << "OpenCV cannot decode the file";
  std::string error;
  const cv::Mat ours = Decode(png, &error);
  if (ours.empty()) return ::testing::AssertionFailure() << "error: " << error;
  if (!error.empty()) return ::testing::AssertionFailure() << "image and error " << error;
  if (!test::SamePixels(ours, expected)) {
    return ::testing::AssertionFailure()
           << "pixels differ (type " << ours.type() << " " << ours.cols << "x" << ours.rows << ")";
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

TEST(PngImage, MatchesOpenCvOnTheFilesItWrites) {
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
            ASSERT_TRUE(SameAsOpenCv(png))
                << "type " << type << " size " << size << " level " << level;
            if (type == CV_8UC1) {
              std::string error;
              ASSERT_TRUE(test::SamePixels(Decode(png, &error), image));
            }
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
    ASSERT_TRUE(SameAsOpenCv(png));
    std::string error;
    ASSERT_TRUE(test::SamePixels(Decode(png, &error), image));
  }
}

// Every color type and bit depth, palettes of every size (short ones with indices past their
// end), tRNS chunks (valid, for colors that occur, and malformed ones libpng ignores),
// interlacing, split IDATs and zlib levels.
TEST(PngImage, MatchesLibpngOnHandMadeFiles) {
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
            ASSERT_TRUE(SameAsOpenCv(test::BuildPng(s, &rng, mask)))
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

TEST(PngImage, LowBitDepthsAreScaledAndTransparencyIgnored) {
  std::mt19937 rng(3);
  test::PngSpec s;
  s.width = 40;
  s.height = 10;
  s.depth = 2;
  std::string error;
  const cv::Mat two_bits = Decode(test::BuildPng(s, &rng), &error);
  ASSERT_EQ(two_bits.type(), CV_8UC1) << error;
  for (int y = 0; y < two_bits.rows; ++y) {
    for (int x = 0; x < two_bits.cols; ++x) ASSERT_EQ(two_bits.at<uint8_t>(y, x) % 85, 0);
  }
  // A tRNS color gives the same gray as without the chunk.
  s.depth = 8;
  s.color = 2;
  const std::string opaque = test::BuildPng(s, &rng, 0x01);
  std::string transparent = opaque;
  std::string trns;
  test::AppendChunk("tRNS", std::string("\0\1\0\0\0\1", 6), &trns);
  transparent.insert(test::ChunkOffsets(opaque)[2].first, trns);
  const cv::Mat a = Decode(opaque, &error);
  ASSERT_EQ(error, "");
  EXPECT_TRUE(test::SamePixels(Decode(transparent, &error), a)) << error;
}

TEST(PngImage, EveryKittiImageMatchesImread) {
  const std::string seq = test::SharedDataDir() + "/kitti/sequences/06";
  STEREOVO_REQUIRE_SHARED_DATA(seq + "/image_0");
  STEREOVO_REQUIRE_SHARED_DATA(seq + "/image_1");
  int images = 0;
  for (const char* folder : {"/image_0", "/image_1"}) {
    for (const auto& entry : fs::directory_iterator(seq + folder)) {
      const std::string path = entry.path().string();
      std::string error;
      const cv::Mat ours = Decode(test::ReadFileBytes(path), &error);
      ASSERT_EQ(error, "") << path;
      ASSERT_TRUE(test::SamePixels(ours, cv::imread(path, cv::IMREAD_UNCHANGED))) << path;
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
  EXPECT_TRUE(image.empty() != error.empty()) << error;
  return error;
}

// Replaces the IHDR field bytes at `offset` (0: width) and fixes its CRC.
std::string WithIhdr(std::string png, size_t offset, const std::string& bytes) {
  png.replace(16 + offset, bytes.size(), bytes);
  test::FixChunkCrc(8, &png);
  return png;
}

TEST(PngImage, TruncatedAndCorruptChunks) {
  std::mt19937 rng(4);
  const std::string png = SmallPng(&rng);
  const auto chunks = test::ChunkOffsets(png);  // IHDR tEXt IDAT IEND
  ASSERT_EQ(chunks[2].second, "IDAT");
  const size_t idat = chunks[2].first;
  const auto truncated = [](size_t n) {
    return "truncated PNG (the file ends at byte " + std::to_string(n) + ")";
  };
  EXPECT_EQ(ErrorOf(png.substr(0, idat + 20)), truncated(idat + 20));
  EXPECT_EQ(ErrorOf(png.substr(0, 8)), truncated(8));
  EXPECT_EQ(ErrorOf(""), truncated(0));
  // Cut inside IEND, its CRC included.
  for (size_t n = png.size() - 12; n < png.size(); ++n) {
    EXPECT_EQ(ErrorOf(png.substr(0, n)), truncated(n));
  }
  std::string corrupt = png;
  corrupt[idat + 10] ^= 0x40;
  EXPECT_EQ(ErrorOf(corrupt), "corrupt PNG (libpng: IDAT: CRC error)");
  corrupt = png;
  corrupt[chunks[1].first + 10] ^= 0x40;  // an ancillary chunk's CRC counts too
  EXPECT_EQ(ErrorOf(corrupt), "corrupt PNG (libpng: tEXt: CRC error)");
  EXPECT_EQ(ErrorOf(png.substr(1)), "corrupt PNG (libpng: Not a PNG file)");
  // Bytes after IEND are ignored.
  std::string error;
  EXPECT_FALSE(Decode(png + "trailing", &error).empty()) << error;
}

TEST(PngImage, RejectsBadHeaders) {
  std::mt19937 rng(5);
  const std::string png = SmallPng(&rng);
  const std::string zero("\0\0\0\0", 4);
  const auto invalid = [](const std::string& why) {
    return "corrupt PNG (libpng: " + why + " in IHDR; Invalid IHDR data)";
  };
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, zero)), invalid("Image width is zero"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 4, zero)), invalid("Image height is zero"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, "\x80\0\0\1")),
            "corrupt PNG (libpng: PNG unsigned integer out of range)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 8, "\3")), invalid("Invalid bit depth"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 8, std::string("\x10\3", 2))),
            invalid("Invalid color type/bit depth combination"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 9, "\5")), invalid("Invalid color type"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 9, "\2")),  // RGB: the rows are too short
            "corrupt PNG (libpng: bad adaptive filter value)");
  EXPECT_EQ(ErrorOf(WithIhdr(png, 10, "\1")), invalid("Unknown compression method"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 11, "\1")), invalid("Invalid filter method"));
  EXPECT_EQ(ErrorOf(WithIhdr(png, 12, "\2")), invalid("Unknown interlace method"));
  // 2^15 x 2^14 pixels: more than 2^28, rejected before any allocation.
  EXPECT_EQ(ErrorOf(WithIhdr(png, 0, std::string("\0\0\x80\0\0\0\x40\0", 8))),
            "PNG image too large (32768x16384 pixels; at most 2^28 are accepted)");
  // 2^14 x 2^14 is allowed, but this file cannot hold it: rejected before any allocation too.
  EXPECT_EQ(
      ErrorOf(WithIhdr(png, 0, std::string("\0\0\x40\0\0\0\x40\0", 8))),
      "corrupt PNG (" + std::to_string(png.size()) + " bytes cannot hold a 16384x16384 image)");
}

TEST(PngImage, RejectsBadChunkStructure) {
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
            "corrupt PNG (libpng: tEXt: missing IHDR)");
  EXPECT_EQ(ErrorOf(sig + chunk(0) + chunk(0) + chunk(2) + chunk(3)),
            "corrupt PNG (libpng: IHDR: out of place)");
  EXPECT_EQ(ErrorOf(sig + chunk(0) + chunk(1) + chunk(3)),  // no image data
            "corrupt PNG (libpng: IEND: out of place)");
  std::string idat1, idat2;
  const std::string idat_data = chunk(2).substr(8, chunk(2).size() - 12);
  test::AppendChunk("IDAT", idat_data.substr(0, 10), &idat1);
  test::AppendChunk("IDAT", idat_data.substr(10), &idat2);
  std::string error;
  EXPECT_FALSE(Decode(sig + chunk(0) + idat1 + idat2 + chunk(3), &error).empty()) << error;
  EXPECT_EQ(ErrorOf(sig + chunk(0) + idat1 + chunk(1) + idat2 + chunk(3)),  // IDATs apart
            "corrupt PNG (libpng: Not enough image data)");
  std::string critical;
  test::AppendChunk("ABCD", "x", &critical);
  EXPECT_EQ(ErrorOf(sig + chunk(0) + critical + chunk(2) + chunk(3)),
            "corrupt PNG (libpng: ABCD: unhandled critical chunk)");
  std::string bad_type;
  test::AppendChunk("ab1d", "x", &bad_type);
  EXPECT_EQ(ErrorOf(sig + chunk(0) + bad_type + chunk(2) + chunk(3)),
            "corrupt PNG (libpng: ab[31]d: invalid chunk type)");
  std::string ancillary;
  test::AppendChunk("abCd", "anything", &ancillary);
  EXPECT_FALSE(Decode(sig + chunk(0) + ancillary + chunk(2) + chunk(3), &error).empty()) << error;
  // Without IEND the file is truncated.
  const std::string no_iend = sig + chunk(0) + chunk(2);
  EXPECT_EQ(ErrorOf(no_iend),
            "truncated PNG (the file ends at byte " + std::to_string(no_iend.size()) + ")");
}

TEST(PngImage, RejectsBadPalettesAndFilters) {
  std::mt19937 rng(7);
  test::PngSpec s;
  s.width = 10;
  s.height = 4;
  s.color = 3;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)),
            "corrupt PNG (libpng: IDAT: Missing PLTE before IDAT)");
  s.palette = "abcd";
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (libpng: PLTE: invalid)");
  s.palette = std::string(3 * 257, 'x');
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (libpng: PLTE: invalid)");
  s.color = 0;
  s.palette.clear();
  s.filter = 5;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (libpng: bad adaptive filter value)");
  s.interlaced = true;
  EXPECT_EQ(ErrorOf(test::BuildPng(s, &rng)), "corrupt PNG (libpng: bad adaptive filter value)");
}

TEST(PngImage, BadImageDataIsReported) {
  std::mt19937 rng(8);
  std::string png = SmallPng(&rng);
  const size_t idat = test::ChunkOffsets(png)[2].first;
  png[idat + 8 + 1] ^= 1;  // zlib header check
  test::FixChunkCrc(idat, &png);
  EXPECT_EQ(ErrorOf(png), "corrupt PNG (libpng: IDAT: incorrect header check)");
  png = SmallPng(&rng);
  const uint32_t length = static_cast<uint32_t>(test::ChunkOffsets(png)[3].first - idat - 12);
  png[idat + 8 + length - 1] ^= 1;  // Adler-32
  test::FixChunkCrc(idat, &png);
  EXPECT_EQ(ErrorOf(png), "corrupt PNG (libpng: IDAT: incorrect data check)");
}

TEST(PngImage, TruncatedFilesNeverCrash) {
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
TEST(PngImage, CorruptDataNeverCrashes) {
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
      if (test::DecodeFailsCleanly(Decode, bad)) ++errors;
    }
  }
  EXPECT_GT(errors, trials * 8 / 10);
}

cv::Mat EncoderImage(int type, cv::Size size, int content, std::mt19937* rng) {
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

cv::Mat OpenCvDecode(const std::string& png) {
  return cv::imdecode(std::vector<uchar>(png.begin(), png.end()), cv::IMREAD_UNCHANGED);
}

TEST(PngImage, EncodeRoundTripsThroughLibpngAndDecodePngGray) {
  std::mt19937 rng(11);
  cv::setRNGSeed(11);
  const cv::Size sizes[] = {{1, 1}, {3, 1}, {1, 3}, {1, 1000}, {1241, 376}, {17, 5}};
  for (int type : {CV_8UC1, CV_8UC3}) {
    for (const cv::Size& size : sizes) {
      for (int content = 0; content < 4; ++content) {
        const cv::Mat image = EncoderImage(type, size, content, &rng);
        for (int level = 0; level <= 9; ++level) {
          if (size.area() > 10000 && level % 4 != 1 && level != 0) continue;  // time
          const std::string png = EncodePng(image, level);
          ASSERT_TRUE(test::SamePixels(OpenCvDecode(png), image))
              << "size " << size << " content " << content << " level " << level;
          std::string error;
          const cv::Mat gray = Decode(png, &error);
          ASSERT_EQ(error, "");
          ASSERT_TRUE(test::SamePixels(gray, test::OpenCvGray(png)));
        }
      }
    }
  }
}

// The inflated image data of a PNG: the filter bytes and filtered rows.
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

TEST(PngImage, EncodeLevelZeroStoresUnfilteredRows) {
  std::mt19937 rng(12);
  const cv::Mat image = EncoderImage(CV_8UC3, cv::Size(300, 200), 2, &rng);
  const std::string png = EncodePng(image, 0);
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
  EXPECT_LT(png.size(), 200 * row * 101 / 100);
}

TEST(PngImage, EncodedFileLayout) {
  std::mt19937 rng(13);
  const std::string png = EncodePng(EncoderImage(CV_8UC1, cv::Size(70, 30), 2, &rng), 1);
  const auto chunks = test::ChunkOffsets(png);
  ASSERT_GE(chunks.size(), 3u);
  EXPECT_EQ(chunks.front().second, "IHDR");
  EXPECT_EQ(chunks.back().second, "IEND");
  for (size_t i = 1; i + 1 < chunks.size(); ++i) EXPECT_EQ(chunks[i].second, "IDAT");
  // 70x30, 8 bits, gray, deflate, adaptive filtering, not interlaced.
  EXPECT_EQ(png.substr(16, 13), std::string("\0\0\0\x46\0\0\0\x1e\x08\0\0\0\0", 13));
  const std::string rgb = EncodePng(EncoderImage(CV_8UC3, cv::Size(2, 2), 0, &rng), 1);
  EXPECT_EQ(rgb[25], 2);  // color type RGB
}

// Higher levels give smaller files of a rendered-like frame and of a plot, and level 0 the
// largest.
TEST(PngImage, EncodeLevelsTradeSpeedForSize) {
  std::mt19937 rng(14);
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
  for (const cv::Mat& image : {EncoderImage(CV_8UC1, cv::Size(1241, 376), 2, &rng), plot}) {
    const size_t stored = EncodePng(image, 0).size();
    const size_t fast = EncodePng(image, 1).size();
    const size_t best = EncodePng(image, 9).size();
    EXPECT_LT(fast, stored);
    EXPECT_LE(best, fast);
    EXPECT_TRUE(test::SamePixels(OpenCvDecode(EncodePng(image, 9)), image));
  }
}

TEST(PngImage, EncodeRejectsWhatItCannotWrite) {
  EXPECT_THROW(EncodePng(cv::Mat(), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_16UC1, cv::Scalar(0)), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC4, cv::Scalar(0)), 1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), -1), std::invalid_argument);
  EXPECT_THROW(EncodePng(cv::Mat(4, 4, CV_8UC1, cv::Scalar(0)), 10), std::invalid_argument);
}

TEST(PngImage, EncodeNonContinuousImages) {
  std::mt19937 rng(15);
  for (int type : {CV_8UC1, CV_8UC3}) {
    const cv::Mat big = EncoderImage(type, cv::Size(50, 40), 0, &rng);
    const cv::Mat roi = big(cv::Rect(3, 5, 31, 17));
    ASSERT_FALSE(roi.isContinuous());
    EXPECT_TRUE(test::SamePixels(OpenCvDecode(EncodePng(roi, 1)), roi));
  }
}

}  // namespace
}  // namespace stereovo
