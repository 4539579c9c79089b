#include "synth/pixel_rays.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/util/error.h"
#include "synth/synthetic_rig.h"

namespace stereovo {
namespace {

TEST(PixelRays, EveryPixelSeesAlongItsUndistortedRay) {
  const RadtanCamera c = SyntheticRig::EurocLike().cam1;
  const PixelRays rays(c);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
  const cv::Mat D = (cv::Mat_<double>(1, 4) << c.k1, c.k2, c.p1, c.p2);
  std::vector<cv::Point2d> pixels, expected;
  for (int v = 0; v < c.height; v += 7) {
    for (int u = 0; u < c.width; u += 5) pixels.emplace_back(u, v);
  }
  pixels.emplace_back(c.width - 1, c.height - 1);
  cv::undistortPoints(
      pixels, expected, K, D, cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
  const StereoCamera& bins = rays.bin_camera();
  for (size_t i = 0; i < pixels.size(); ++i) {
    const PixelRays::Ray& r = rays.at(static_cast<int>(pixels[i].x), static_cast<int>(pixels[i].y));
    ASSERT_NEAR(r.x, expected[i].x, 1e-10) << pixels[i];
    ASSERT_NEAR(r.y, expected[i].y, 1e-10) << pixels[i];
    // The ray's pixel in the wider pinhole grid of the screen-space bins.
    EXPECT_EQ(r.bin_u, static_cast<int>(std::floor(bins.fx * r.x + bins.cx)));
    EXPECT_EQ(r.bin_v, static_cast<int>(std::floor(bins.fy * r.y + bins.cy)));
    EXPECT_GE(r.bin_u, 1);
    EXPECT_GE(r.bin_v, 1);
    EXPECT_LT(r.bin_u, bins.width - 1);
    EXPECT_LT(r.bin_v, bins.height - 1);
  }
  // Barrel distortion: the corners look further out than a pinhole's, so the grid is wider,
  // and their pixels are larger on the normalised plane than the centre's (1 / f there).
  EXPECT_GT(bins.width, c.width + 100);
  EXPECT_GT(bins.height, c.height + 50);
  const double centre = rays.at(static_cast<int>(c.cx), static_cast<int>(c.cy)).footprint;
  EXPECT_NEAR(centre, 1.0 / std::sqrt(c.fx * c.fy), 1e-5);
  EXPECT_GT(rays.at(0, 0).footprint, 1.3 * centre);
}

TEST(PixelRays, PinholeRaysAndBadDistortion) {
  const RadtanCamera c = SyntheticRig::EurocLike().cam0.WithoutDistortion();
  const PixelRays rays(c);
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{751, 479}, std::pair{300, 200}}) {
    EXPECT_DOUBLE_EQ(rays.at(u, v).x, (u - c.cx) / c.fx);
    EXPECT_DOUBLE_EQ(rays.at(u, v).y, (v - c.cy) / c.fy);
    EXPECT_DOUBLE_EQ(rays.at(u, v).footprint, 1.0 / std::sqrt(c.fx * c.fy));
  }
  EXPECT_LE(rays.bin_camera().width, c.width + 5);
  RadtanCamera folded = c;
  folded.k1 = -0.6;
  EXPECT_THROW(PixelRays{folded}, InputError);
}

}  // namespace
}  // namespace stereovo
