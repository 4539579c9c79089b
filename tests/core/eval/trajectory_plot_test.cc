#include "core/eval/trajectory_plot.h"

#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

Pose At(double x, double z) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(x, 0.0, z);
  return T;
}

// A 100 m square driven once, a pose every metre, starting at (0, 0): (50, 0) is pose 50 and
// (50, 100) is pose 250.
std::vector<Pose> Square() {
  std::vector<Pose> poses;
  for (int i = 0; i < 100; ++i) poses.push_back(At(i, 0));
  for (int i = 0; i < 100; ++i) poses.push_back(At(100, i));
  for (int i = 0; i < 100; ++i) poses.push_back(At(100 - i, 100));
  for (int i = 0; i <= 100; ++i) poses.push_back(At(0, 100 - i));
  return poses;
}

// How much redder than grey a pixel is (the first series is drawn red).
int Redness(const cv::Vec3b& bgr) { return bgr[2] - std::max(bgr[0], bgr[1]); }

TEST(TrajectoryPlot, LoopIsADashedLineInTheSeriesColourBetweenItsTwoPositions) {
  const std::vector<Pose> gt = Square();
  PlotSeries series{"estimate", gt, {}};
  const cv::Mat without = RenderTrajectoryPlot(gt, {series}, TrajectoryPlotOptions());
  series.loops = {{50, 250}};
  const cv::Mat with = RenderTrajectoryPlot(gt, {series}, TrajectoryPlotOptions());
  ASSERT_EQ(with.size(), without.size());

  // The column holding most of the new red pixels: the loop runs straight up from (50, 0).
  std::vector<int> new_red(with.cols, 0);
  for (int y = 0; y < with.rows; ++y) {
    for (int x = 0; x < with.cols; ++x) {
      const cv::Vec3b a = without.at<cv::Vec3b>(y, x);
      const cv::Vec3b b = with.at<cv::Vec3b>(y, x);
      if (a != b && Redness(b) > 50) ++new_red[x];
    }
  }
  const int column =
      static_cast<int>(std::max_element(new_red.begin(), new_red.end()) - new_red.begin());
  // The two ends: the rows where that column crosses the square's top and bottom edges, the
  // only red of the column before the loop was added.
  int top = -1, bottom = -1;
  for (int y = 0; y < without.rows; ++y) {
    if (Redness(without.at<cv::Vec3b>(y, column)) <= 50) continue;
    if (top < 0) top = y;
    bottom = y;
  }
  ASSERT_GT(bottom - top, 300) << "column " << column << " rows " << top << "-" << bottom;
  // Between the ends, inside the square: the dashes (6 px on, 4 off) cover more than half of
  // the rows, each a new red pixel within a pixel of the column; before, the inside was empty.
  int red_rows = 0, rows = 0;
  for (int y = top + 15; y <= bottom - 15; ++y) {
    ++rows;
    bool red = false;
    for (int x = column - 1; x <= column + 1; ++x) {
      EXPECT_LE(Redness(without.at<cv::Vec3b>(y, x)), 0) << x << "," << y;
      red = red || Redness(with.at<cv::Vec3b>(y, x)) > 50;
    }
    red_rows += red ? 1 : 0;
  }
  EXPECT_GT(red_rows, rows / 2) << red_rows << " of " << rows;
  EXPECT_LT(red_rows, rows) << "dashed, not solid";
  // Nothing of it left or right of the line inside the square (away from the legend's corner).
  for (int y = top + 15; y <= bottom - 15; ++y) {
    for (int dx : {-40, -20, 20, 40}) {
      EXPECT_EQ(with.at<cv::Vec3b>(y, column + dx), without.at<cv::Vec3b>(y, column + dx));
    }
  }
}

TEST(TrajectoryPlot, NoLoopsDrawsNothingExtra) {
  const std::vector<Pose> gt = Square();
  const PlotSeries plain{"estimate", gt, {}};
  PlotSeries empty_loops = plain;
  empty_loops.loops.clear();
  const cv::Mat a = RenderTrajectoryPlot(gt, {plain}, TrajectoryPlotOptions());
  const cv::Mat b = RenderTrajectoryPlot(gt, {empty_loops}, TrajectoryPlotOptions());
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  // A loop changes the legend ("1 loop") besides drawing the line.
  PlotSeries looped = plain;
  looped.loops = {{50, 250}};
  const cv::Mat c = RenderTrajectoryPlot(gt, {looped}, TrajectoryPlotOptions());
  EXPECT_GT(cv::norm(a, c, cv::NORM_INF), 0.0);
}

TEST(TrajectoryPlot, LoopOutsideTheSeriesIsAnInputErrorNamingThePair) {
  const std::vector<Pose> gt = Square();
  const int n = static_cast<int>(gt.size());
  for (const std::pair<int, int>& pair :
       std::vector<std::pair<int, int>>{{0, n}, {-1, 5}, {n + 3, 2}}) {
    PlotSeries series{"estimate", gt, {}};
    series.loops = {{1, 2}, pair};
    const std::string expected = "plot series 'estimate': loop (" + std::to_string(pair.first) +
                                 ", " + std::to_string(pair.second) + ") is outside its " +
                                 std::to_string(n) + " poses";
    try {
      RenderTrajectoryPlot(gt, {series}, TrajectoryPlotOptions());
      ADD_FAILURE() << "no error for " << expected;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(expected), std::string::npos) << e.what();
    }
  }
}

TEST(TrajectoryPlot, LoopToANonFinitePoseIsLeftOut) {
  std::vector<Pose> poses = Square();
  poses[250].translation().x() = std::numeric_limits<double>::quiet_NaN();
  PlotSeries series{"estimate", poses, {}};
  const cv::Mat without = RenderTrajectoryPlot(Square(), {series}, TrajectoryPlotOptions());
  series.loops = {{50, 250}, {60, 240}};
  const cv::Mat with = RenderTrajectoryPlot(Square(), {series}, TrajectoryPlotOptions());
  // The other loop is drawn.
  EXPECT_GT(cv::norm(without, with, cv::NORM_INF), 0.0);
}

}  // namespace
}  // namespace stereovo
