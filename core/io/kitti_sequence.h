#pragma once

#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "core/geometry/camera.h"
#include "core/io/stereo_frame.h"

namespace stereovo {

// A KITTI odometry sequence folder: image_0/ (left), image_1/ (right), calib.txt and an optional
// times.txt. A camera folder holds NNNNNN.png, .jpg, .jpeg, .pgm or .ppm files (the extension in
// any case, one extension per folder; the two folders may differ), read by ReadGrayImage; other
// files are ignored. Opening checks the layout (both folders, one extension each, equal counts,
// contiguous numbering from 0, the calibration, the times and the size of the first pair);
// frames are then decoded one at a time by Read(), so the sequence is never held in memory.
class KittiSequence {
 public:
  // Throws InputError naming the offending file or folder.
  static KittiSequence Open(const std::string& dir);

  size_t size() const { return left_paths_.size(); }
  const StereoCamera& camera() const { return camera_; }
  const std::vector<double>& timestamps() const { return timestamps_; }
  bool has_times_file() const { return has_times_file_; }
  const std::string& dir() const { return dir_; }
  const std::string& left_path(size_t i) const { return left_paths_[i]; }
  const std::string& right_path(size_t i) const { return right_paths_[i]; }

  // Decodes pair i (color images are converted to gray). Throws InputError naming the file when
  // it is unreadable or its size differs from the calibration's image size.
  StereoFrame Read(size_t i) const;

 private:
  struct DecodedPair {
    std::mutex mutex;
    cv::Mat left, right;
  };

  std::string dir_;
  StereoCamera camera_;
  std::vector<std::string> left_paths_;
  std::vector<std::string> right_paths_;
  std::vector<double> timestamps_;
  bool has_times_file_ = false;
  std::shared_ptr<DecodedPair> first_pair_;  // decoded by Open(), handed to the first Read(0)
};

// Reads times.txt: one finite, non-decreasing number a line. Throws InputError with the line.
std::vector<double> ReadTimes(const std::string& path);

}  // namespace stereovo
