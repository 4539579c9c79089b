#pragma once

// Helpers for the command tests that run `stereovo run` on a few frames of the shared KITTI
// clip (../shared/data/kitti/sequences/06), copied into a temporary folder at test time.
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "test_support.h"

namespace stereovo::test {

inline std::string ClipDir() { return SharedDataDir() + "/kitti/sequences/06"; }

// Makes `root` a KITTI dataset root holding the shared clip as sequence 06: sequences/06 and
// poses/06.txt are links to the shared data. Does nothing (the test's SetUp then skips or
// fails) when the shared data is missing.
inline void LinkClipIntoDatasetRoot(const std::filesystem::path& root) {
  namespace fs = std::filesystem;
  const std::string shared = SharedDataDir() + "/kitti";
  if (!fs::is_regular_file(shared + "/poses/06.txt")) return;
  fs::create_directories(root / "sequences");
  fs::create_directories(root / "poses");
  fs::create_directory_symlink(shared + "/sequences/06", root / "sequences/06");
  fs::create_symlink(shared + "/poses/06.txt", root / "poses/06.txt");
}

inline std::string FrameName(int i) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%06d.png", i);
  return buf;
}

inline std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

inline void WriteFile(const std::string& path, const std::string& content) {
  std::ofstream(path, std::ios::binary) << content;
}

// Builds a sequence folder in `dir` whose frame k is frame source[k] of the clip (left and right
// images, renumbered from 0) and copies calib.txt. With `link` the images are symbolic links
// (for long inputs that the test does not modify).
inline void MakeSequence(const std::string& dir, const std::vector<int>& source,
                         bool link = false) {
  namespace fs = std::filesystem;
  for (const char* side : {"image_0", "image_1"}) {
    fs::create_directories(fs::path(dir) / side);
    for (size_t k = 0; k < source.size(); ++k) {
      const fs::path from = fs::path(ClipDir()) / side / FrameName(source[k]);
      const fs::path to = fs::path(dir) / side / FrameName(static_cast<int>(k));
      if (link) {
        fs::create_symlink(fs::absolute(from), to);
      } else {
        fs::copy_file(from, to, fs::copy_options::overwrite_existing);
      }
    }
  }
  fs::copy_file(fs::path(ClipDir()) / "calib.txt", fs::path(dir) / "calib.txt",
                fs::copy_options::overwrite_existing);
}

// Like MakeSequence, with each image re-encoded as a JPEG file of the given quality (NNNNNN.jpg,
// written by OpenCV).
inline void MakeJpegSequence(const std::string& dir, const std::vector<int>& source, int quality) {
  namespace fs = std::filesystem;
  for (const char* side : {"image_0", "image_1"}) {
    fs::create_directories(fs::path(dir) / side);
    for (size_t k = 0; k < source.size(); ++k) {
      const cv::Mat image = cv::imread((fs::path(ClipDir()) / side / FrameName(source[k])).string(),
                                       cv::IMREAD_UNCHANGED);
      std::string name = FrameName(static_cast<int>(k));
      name.replace(name.size() - 4, 4, ".jpg");
      cv::imwrite((fs::path(dir) / side / name).string(), image,
                  {cv::IMWRITE_JPEG_QUALITY, quality});
    }
  }
  fs::copy_file(fs::path(ClipDir()) / "calib.txt", fs::path(dir) / "calib.txt",
                fs::copy_options::overwrite_existing);
}

inline std::vector<int> Range(int first, int count) {
  std::vector<int> v;
  for (int i = 0; i < count; ++i) v.push_back(first + i);
  return v;
}

inline std::string LeftPath(const std::string& dir, int i) {
  return dir + "/image_0/" + FrameName(i);
}
inline std::string RightPath(const std::string& dir, int i) {
  return dir + "/image_1/" + FrameName(i);
}

// A KITTI pose file parsed line by line. `complete` is false when a line does not hold exactly
// 12 numbers or a number is not finite (NaN, inf, text).
struct PoseFile {
  bool exists = false;
  bool complete = true;
  std::vector<std::vector<double>> rows;
};

inline PoseFile ParsePoseFile(const std::string& path) {
  PoseFile file;
  std::ifstream in(path);
  if (!in) return file;
  file.exists = true;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::vector<double> row;
    std::string token;
    while (fields >> token) {
      char* end = nullptr;
      const double v = std::strtod(token.c_str(), &end);
      if (end != token.c_str() + token.size() || !std::isfinite(v)) file.complete = false;
      row.push_back(v);
    }
    if (row.size() != 12) file.complete = false;
    file.rows.push_back(row);
  }
  return file;
}

// The lines of a command's output that are not warnings (missing times.txt, ...).
inline std::vector<std::string> NonWarningLines(const std::string& output) {
  std::vector<std::string> lines;
  std::istringstream in(output);
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("warning:", 0) == 0) continue;
    lines.push_back(line);
  }
  return lines;
}

// Files in `dir` whose name contains ".tmp." (left-over atomic-write temporaries).
inline std::vector<std::string> TempFilesIn(const std::string& dir) {
  std::vector<std::string> found;
  std::error_code ec;
  for (const auto& e : std::filesystem::recursive_directory_iterator(dir, ec)) {
    const std::string name = e.path().filename().string();
    if (name.find(".tmp.") != std::string::npos) found.push_back(e.path().string());
  }
  return found;
}

}  // namespace stereovo::test
