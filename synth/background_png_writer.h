#pragma once

#include <exception>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

namespace stereovo {

// Encodes and writes one frame's PNG files on a thread of its own while the caller renders the
// next frame; the files are the same bytes as when written in turn. Each file is written
// atomically (core/io/atomic_file.h). Write() first waits for the previous frame's files and
// rethrows their error, so errors surface in frame order; Finish() waits for the last frame.
class BackgroundPngWriter {
 public:
  explicit BackgroundPngWriter(int compression) : compression_(compression) {}
  ~BackgroundPngWriter();  // waits for the thread; an error not yet rethrown is dropped
  BackgroundPngWriter(const BackgroundPngWriter&) = delete;
  BackgroundPngWriter& operator=(const BackgroundPngWriter&) = delete;

  // (path, CV_8UC1 image) pairs.
  void Write(std::vector<std::pair<std::string, cv::Mat>> files);
  void Finish();

 private:
  int compression_;
  std::thread thread_;
  std::exception_ptr error_;
};

}  // namespace stereovo
