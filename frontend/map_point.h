#pragma once

#include <Eigen/Core>
#include <opencv2/core.hpp>

namespace stereovo {

// A landmark as the frontend sees it: world position, a representative descriptor (one row)
// and the pyramid octave it was observed at.
struct MapPoint {
  int id = -1;
  Eigen::Vector3d p_w = Eigen::Vector3d::Zero();
  cv::Mat descriptor;
  int octave = 0;
};

}  // namespace stereovo
