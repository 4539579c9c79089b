#include "core/kitti_sequence.h"

#include <algorithm>
#include <array>
#include <cctype>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <mutex>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "core/error.h"
#include "core/text_parsing.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

bool IsImageName(const std::string& name) {
  const std::string ext = fs::path(name).extension().string();
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm";
}

// Lists the images of one folder, sorted, and checks that they are numbered 0, 1, 2, ...
std::vector<std::string> ListNumberedImages(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) ThrowInputError(folder.string(), 0, "missing image folder");
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_regular_file() && IsImageName(name)) names.push_back(name);
  }
  if (ec) ThrowInputError(folder.string(), 0, "cannot list folder: " + ec.message());
  if (names.empty()) ThrowInputError(folder.string(), 0, "no images in folder");
  std::sort(names.begin(), names.end());
  std::vector<std::string> paths;
  paths.reserve(names.size());
  for (size_t i = 0; i < names.size(); ++i) {
    const std::string stem = fs::path(names[i]).stem().string();
    const bool numeric = !stem.empty() && std::all_of(stem.begin(), stem.end(), [](char c) {
      return std::isdigit(static_cast<unsigned char>(c)) != 0;
    });
    // More than 9 digits cannot be a frame index here (and std::stol would throw out_of_range).
    if (!numeric || stem.size() - std::min(stem.find_first_not_of('0'), stem.size()) > 9) {
      ThrowInputError((folder / names[i]).string(), 0, "image name is not a frame number");
    }
    const long number = std::stol(stem);
    if (number != static_cast<long>(i)) {
      ThrowInputError(folder.string(), 0,
                      "gap in the frame numbering: expected frame " + std::to_string(i) +
                          ", found " + names[i]);
    }
    paths.push_back((folder / names[i]).string());
  }
  return paths;
}

// libpng (inside OpenCV) prints its own "libpng error: ..." line to stderr on a cut-off or
// corrupt PNG, and OpenCV offers no way to silence it. So the chunk structure is checked first:
// every chunk complete, every CRC right, IEND reached. Returns "" when the file is sound or not
// a PNG at all (other formats are left to the decoder), else what is wrong.
std::string PngDefect(const std::vector<uchar>& b) {
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (b.size() < 8 || std::memcmp(b.data(), kSignature, 8) != 0) return "";
  // CRC-32 (the PNG/zlib polynomial), slicing by 8: table[k][n] is the CRC of byte n followed
  // by k zero bytes, so eight input bytes are folded per step.
  static const std::array<std::array<uint32_t, 256>, 8> kCrcTables = [] {
    std::array<std::array<uint32_t, 256>, 8> t{};
    for (uint32_t n = 0; n < 256; ++n) {
      uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
      t[0][n] = c;
    }
    for (uint32_t n = 0; n < 256; ++n) {
      for (int k = 1; k < 8; ++k) t[k][n] = (t[k - 1][n] >> 8) ^ t[0][t[k - 1][n] & 0xFFu];
    }
    return t;
  }();
  const auto crc32 = [&](size_t from, size_t to) {
    uint32_t crc = 0xFFFFFFFFu;
    size_t i = from;
    for (; i + 8 <= to; i += 8) {
      const uint32_t lo = crc ^ (uint32_t{b[i]} | uint32_t{b[i + 1]} << 8 |
                                 uint32_t{b[i + 2]} << 16 | uint32_t{b[i + 3]} << 24);
      crc = kCrcTables[7][lo & 0xFFu] ^ kCrcTables[6][(lo >> 8) & 0xFFu] ^
            kCrcTables[5][(lo >> 16) & 0xFFu] ^ kCrcTables[4][lo >> 24] ^ kCrcTables[3][b[i + 4]] ^
            kCrcTables[2][b[i + 5]] ^ kCrcTables[1][b[i + 6]] ^ kCrcTables[0][b[i + 7]];
    }
    for (; i < to; ++i) crc = kCrcTables[0][(crc ^ b[i]) & 0xFFu] ^ (crc >> 8);
    return crc ^ 0xFFFFFFFFu;
  };
  const auto be32 = [&](size_t at) {
    return (uint32_t{b[at]} << 24) | (uint32_t{b[at + 1]} << 16) | (uint32_t{b[at + 2]} << 8) |
           uint32_t{b[at + 3]};
  };
  size_t pos = 8;
  while (true) {
    // A chunk: 4-byte length, 4-byte type, data, 4-byte CRC of type and data.
    if (b.size() - pos < 12 || be32(pos) > b.size() - pos - 12) {
      return "truncated PNG (the file ends inside a chunk at byte " + std::to_string(pos) + ")";
    }
    const size_t length = be32(pos);
    if (crc32(pos + 4, pos + 8 + length) != be32(pos + 8 + length)) {
      return "corrupt PNG (CRC mismatch in the chunk at byte " + std::to_string(pos) + ")";
    }
    const bool end = std::memcmp(&b[pos + 4], "IEND", 4) == 0;
    pos += 12 + length;
    if (end) return "";
  }
}

}  // namespace

std::vector<double> ReadTimes(const std::string& path) {
  const std::vector<std::string> lines = ReadLines(path);
  std::vector<double> times;
  for (size_t i = 0; i < lines.size(); ++i) {
    const int line_no = static_cast<int>(i) + 1;
    if (IsBlank(lines[i])) continue;
    const std::vector<std::string> tokens = SplitWhitespace(lines[i]);
    double t = 0.0;
    if (tokens.size() != 1 || !ParseFiniteDouble(tokens[0], &t)) {
      ThrowInputError(path, line_no, "expected one finite number (seconds)");
    }
    if (!times.empty() && t < times.back()) {
      ThrowInputError(path, line_no, "timestamps must not decrease");
    }
    times.push_back(t);
  }
  if (times.empty()) ThrowInputError(path, 0, "no timestamps in file (empty)");
  return times;
}

namespace {

// Silences std::cerr while at least one instance exists, on any thread: the first one saves
// the stream buffer, the last one restores it (several frames may be decoding at once).
class CerrSilencer {
 public:
  CerrSilencer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (active_++ == 0) saved_ = std::cerr.rdbuf(nullptr);
  }
  ~CerrSilencer() {
    const std::lock_guard<std::mutex> lock(mutex_);
    if (--active_ == 0) std::cerr.rdbuf(saved_);
  }
  CerrSilencer(const CerrSilencer&) = delete;
  CerrSilencer& operator=(const CerrSilencer&) = delete;

 private:
  static inline std::mutex mutex_;
  static inline int active_ = 0;
  static inline std::streambuf* saved_ = nullptr;
};

}  // namespace

cv::Mat ReadGrayImage(const std::string& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) ThrowInputError(path, 0, "image file is missing");
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) ThrowInputError(path, 0, "cannot read image file: " + ec.message());
  if (size == 0) ThrowInputError(path, 0, "image file is empty (0 bytes)");
  std::vector<uchar> bytes(size);
  std::ifstream in(path, std::ios::binary);
  if (!in.read(reinterpret_cast<char*>(bytes.data()), static_cast<std::streamsize>(size))) {
    ThrowInputError(path, 0, "cannot read image file");
  }
  const std::string defect = PngDefect(bytes);
  if (!defect.empty()) ThrowInputError(path, 0, "cannot decode image: " + defect);
  cv::Mat img;
  try {
    // On bad data OpenCV's decoder prints "imdecode_(''): can't read data: ..." to std::cerr
    // itself; the failure is reported below as one line instead. The project itself never
    // writes to std::cerr, so silencing it while any decode runs loses nothing.
    const CerrSilencer silence_cerr;
    img = cv::imdecode(bytes, cv::IMREAD_UNCHANGED);
  } catch (const cv::Exception& e) {
    ThrowInputError(path, 0, "cannot decode image: " + e.err);  // what() ends in a newline
  }
  if (img.empty()) ThrowInputError(path, 0, "cannot decode image (corrupt or truncated)");
  if (img.depth() == CV_16U) img.convertTo(img, CV_8U, 1.0 / 256.0);
  if (img.depth() != CV_8U) ThrowInputError(path, 0, "unsupported pixel depth (need 8 bits)");
  if (img.channels() == 3) {
    cv::cvtColor(img, img, cv::COLOR_BGR2GRAY);
  } else if (img.channels() == 4) {
    cv::cvtColor(img, img, cv::COLOR_BGRA2GRAY);
  } else if (img.channels() != 1) {
    ThrowInputError(path, 0, "unsupported channel count " + std::to_string(img.channels()));
  }
  return img;
}

KittiSequence KittiSequence::Open(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowInputError(dir, 0, "sequence folder does not exist");
  KittiSequence seq;
  seq.dir_ = dir;
  const fs::path root(dir);
  seq.left_paths_ = ListNumberedImages(root / "image_0");
  seq.right_paths_ = ListNumberedImages(root / "image_1");
  if (seq.left_paths_.size() != seq.right_paths_.size()) {
    ThrowInputError(dir, 0,
                    "left and right image counts differ: image_0 has " +
                        std::to_string(seq.left_paths_.size()) + ", image_1 has " +
                        std::to_string(seq.right_paths_.size()));
  }
  const std::string calib = (root / "calib.txt").string();
  if (!fs::is_regular_file(calib, ec)) ThrowInputError(calib, 0, "calibration file is missing");
  seq.camera_ = LoadKittiCalib(calib);

  const std::string times = (root / "times.txt").string();
  if (fs::is_regular_file(times, ec)) {
    seq.timestamps_ = ReadTimes(times);
    seq.has_times_file_ = true;
    if (seq.timestamps_.size() != seq.size()) {
      ThrowInputError(times, 0,
                      "has " + std::to_string(seq.timestamps_.size()) + " timestamps for " +
                          std::to_string(seq.size()) + " frames");
    }
  } else {
    seq.timestamps_.resize(seq.size());
    for (size_t i = 0; i < seq.size(); ++i) seq.timestamps_[i] = 0.1 * static_cast<double>(i);
  }

  // The first pair fixes the image size; every later pair is checked against it.
  const cv::Mat left = ReadGrayImage(seq.left_paths_[0]);
  const cv::Mat right = ReadGrayImage(seq.right_paths_[0]);
  if (left.size() != right.size()) {
    ThrowInputError(seq.right_paths_[0], 0,
                    "size " + std::to_string(right.cols) + "x" + std::to_string(right.rows) +
                        " differs from the left image's " + std::to_string(left.cols) + "x" +
                        std::to_string(left.rows));
  }
  seq.camera_.width = left.cols;
  seq.camera_.height = left.rows;
  seq.camera_.Validate(calib);
  return seq;
}

StereoFrame KittiSequence::Read(size_t i) const {
  StereoFrame frame;
  frame.index = static_cast<int>(i);
  frame.timestamp = timestamps_[i];
  frame.left = ReadGrayImage(left_paths_[i]);
  frame.right = ReadGrayImage(right_paths_[i]);
  for (const auto* p : {&left_paths_[i], &right_paths_[i]}) {
    const cv::Mat& img = (p == &left_paths_[i]) ? frame.left : frame.right;
    if (img.cols != camera_.width || img.rows != camera_.height) {
      ThrowInputError(*p, 0,
                      "image size " + std::to_string(img.cols) + "x" + std::to_string(img.rows) +
                          " differs from the sequence's " + std::to_string(camera_.width) + "x" +
                          std::to_string(camera_.height));
    }
  }
  return frame;
}

}  // namespace stereovo
