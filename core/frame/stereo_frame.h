#pragma once

#include <string>

#include <opencv2/core.hpp>

namespace stereovo {

// One rectified stereo pair, 8-bit grayscale, left and right of equal size.
struct StereoFrame {
  int index = 0;
  double timestamp = 0.0;
  cv::Mat left;
  cv::Mat right;
};

}  // namespace stereovo
