#pragma once

#include <string>
#include <utility>
#include <vector>

#include <opencv2/core.hpp>

#include "core/eval/kitti_metric.h"
#include "core/geometry/se3.h"

namespace stereovo {

// One estimated trajectory on the plot.
struct PlotSeries {
  std::string label;
  std::vector<Pose> poses;
  std::vector<KittiLengthError> per_length;  // lengths without segments are left out
  // Loops closed by the run, as index pairs into `poses`: each is drawn in the top view as a
  // thin dashed line between the two camera positions, and the legend counts them. (The "= {}"
  // lets a braced {label, poses, per_length} leave it out without -Wmissing-field-initializers.)
  std::vector<std::pair<int, int>> loops = {};
};

struct TrajectoryPlotOptions {
  int width = 1600;
  int height = 800;
  std::string title;  // drawn above both panels when not empty

  // Throws InputError when the image would be too small to hold the two panels.
  void Validate() const;
};

// Two panels on a white background: (1) top view (x right, z up) of the ground truth in black and
// each estimate in its own colour, with start (circle) and end (square) marks, equal axis
// scaling and a legend; (2) translation error (%) against segment length for each estimate.
// Throws InputError naming the series and the pair when a loop's index is outside its poses.
cv::Mat RenderTrajectoryPlot(const std::vector<Pose>& gt, const std::vector<PlotSeries>& estimates,
                             const TrajectoryPlotOptions& options);

// Writes the image as a PNG file (EncodePng) through a temporary file renamed into place
// (WriteFileAtomically). Throws InputError naming `path` when it does not end in .png or the
// write fails.
void WritePlotImage(const std::string& path, const cv::Mat& image);

// Colour (BGR) of the i-th estimate: red first, then other distinct colours.
cv::Scalar SeriesColor(size_t index);

}  // namespace stereovo
