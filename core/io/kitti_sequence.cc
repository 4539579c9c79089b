#include "core/io/kitti_sequence.h"

#include <algorithm>
#include <cctype>
#include <filesystem>
#include <map>

#include "core/io/gray_image.h"
#include "core/io/kitti_calib.h"
#include "core/io/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

// The extension of a file name in lower case (".png" for "000000.PNG").
std::string LowerExtension(const std::string& name) {
  std::string ext = fs::path(name).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

bool IsImageExtension(const std::string& ext) {
  return ext == ".png" || ext == ".jpg" || ext == ".jpeg" || ext == ".pgm" || ext == ".ppm";
}

// Lists the images of one folder, sorted, and checks that they share one extension and are
// numbered 0, 1, 2, ...
std::vector<std::string> ListNumberedImages(const fs::path& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec)) ThrowInputError(folder.string(), 0, "missing image folder");
  std::vector<std::string> names;
  std::map<std::string, int> extensions;  // lower-case extension: number of files
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    const std::string ext = LowerExtension(name);
    std::error_code file_ec;
    if (entry.is_regular_file(file_ec) && IsImageExtension(ext)) {
      names.push_back(name);
      ++extensions[ext];
    }
  }
  if (ec) ThrowInputError(folder.string(), 0, "cannot list folder: " + ec.message());
  if (names.empty()) ThrowInputError(folder.string(), 0, "no images in folder");
  if (extensions.size() > 1) {
    std::string found;
    for (const auto& [ext, count] : extensions) {
      found += (found.empty() ? "" : ", ") + ext + ": " + std::to_string(count) +
               (count == 1 ? " file" : " files");
    }
    ThrowInputError(
        folder.string(), 0,
        "images with different extensions (" + found + "); a camera folder must hold one kind");
  }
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
  // Kept for the first Read(0), which most runs start with: decoding it twice would delay the
  // first frame.
  seq.first_pair_ = std::make_shared<DecodedPair>();
  seq.first_pair_->left = left;
  seq.first_pair_->right = right;
  return seq;
}

StereoFrame KittiSequence::Read(size_t i) const {
  StereoFrame frame;
  frame.index = static_cast<int>(i);
  frame.timestamp = timestamps_[i];
  if (i == 0 && first_pair_) {
    const std::lock_guard<std::mutex> lock(first_pair_->mutex);
    frame.left = std::move(first_pair_->left);  // taken once; later reads decode again
    frame.right = std::move(first_pair_->right);
  }
  if (frame.left.empty()) frame.left = ReadGrayImage(left_paths_[i]);
  if (frame.right.empty()) frame.right = ReadGrayImage(right_paths_[i]);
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
