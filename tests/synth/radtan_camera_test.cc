#include "synth/radtan_camera.h"

#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>

#include "core/util/error.h"
#include "synth/synthetic_rig.h"

namespace stereovo {
namespace {

cv::Mat CameraMatrix(const RadtanCamera& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

cv::Mat Coefficients(const RadtanCamera& c) {
  return (cv::Mat_<double>(1, 4) << c.k1, c.k2, c.p1, c.p2);
}

// Pixels over the whole image, corners included.
std::vector<cv::Point2d> GridPixels(const RadtanCamera& c) {
  std::vector<cv::Point2d> pixels;
  for (int v = 0; v < c.height; v += 37) {
    for (int u = 0; u < c.width; u += 41) pixels.emplace_back(u, v);
  }
  for (const cv::Point2d p :
       {cv::Point2d(0, 0), cv::Point2d(c.width - 1, 0), cv::Point2d(0, c.height - 1),
        cv::Point2d(c.width - 1, c.height - 1)}) {
    pixels.push_back(p);
  }
  return pixels;
}

TEST(RadtanCamera, ProjectIsOpenCvsProjectPoints) {
  for (const RadtanCamera& c : {SyntheticRig::EurocLike().cam0, SyntheticRig::EurocLike().cam1}) {
    std::vector<cv::Point3d> points;
    for (double x = -1.2; x <= 1.2; x += 0.3) {
      for (double y = -0.8; y <= 0.8; y += 0.2) points.emplace_back(2.0 * x, 2.0 * y, 2.0);
    }
    std::vector<cv::Point2d> expected;
    cv::projectPoints(points, cv::Vec3d(0, 0, 0), cv::Vec3d(0, 0, 0), CameraMatrix(c),
                      Coefficients(c), expected);
    for (size_t i = 0; i < points.size(); ++i) {
      const Eigen::Vector2d uv = c.Project({points[i].x, points[i].y, points[i].z});
      EXPECT_NEAR(uv.x(), expected[i].x, 1e-9);
      EXPECT_NEAR(uv.y(), expected[i].y, 1e-9);
    }
  }
}

TEST(RadtanCamera, DistortionJacobianMatchesNumericDifferences) {
  const RadtanCamera c = SyntheticRig::EurocLike().cam1;
  for (const Eigen::Vector2d& p :
       {Eigen::Vector2d(0.1, -0.2), Eigen::Vector2d(-0.9, 0.6), Eigen::Vector2d(1.1, 0.7)}) {
    Eigen::Matrix2d J;
    c.Distort(p, &J);
    const double h = 1e-6;
    for (int k = 0; k < 2; ++k) {
      const Eigen::Vector2d e = h * Eigen::Vector2d::Unit(k);
      const Eigen::Vector2d numeric = (c.Distort(p + e) - c.Distort(p - e)) / (2.0 * h);
      EXPECT_NEAR((J.col(k) - numeric).norm(), 0.0, 1e-8);
    }
  }
}

TEST(RadtanCamera, UndistortInvertsProjectAndMatchesConvergedUndistortPoints) {
  const RadtanCamera c = SyntheticRig::EurocLike().cam0;
  const std::vector<cv::Point2d> pixels = GridPixels(c);
  std::vector<cv::Point2d> converged, default_iterations;
  cv::undistortPoints(
      pixels, converged, CameraMatrix(c), Coefficients(c), cv::noArray(), cv::noArray(),
      cv::TermCriteria(cv::TermCriteria::COUNT | cv::TermCriteria::EPS, 200, 1e-14));
  cv::undistortPoints(pixels, default_iterations, CameraMatrix(c), Coefficients(c));
  double worst_default = 0.0;
  for (size_t i = 0; i < pixels.size(); ++i) {
    Eigen::Vector2d xy;
    ASSERT_TRUE(c.Undistort(pixels[i].x, pixels[i].y, &xy));
    // Back to the same pixel to 1e-9 px ...
    const Eigen::Vector2d uv = c.Project({xy.x(), xy.y(), 1.0});
    EXPECT_NEAR(uv.x(), pixels[i].x, 1e-9);
    EXPECT_NEAR(uv.y(), pixels[i].y, 1e-9);
    // ... and OpenCV's iteration, run to convergence, agrees.
    EXPECT_NEAR(xy.x(), converged[i].x, 1e-10);
    EXPECT_NEAR(xy.y(), converged[i].y, 1e-10);
    worst_default = std::max(worst_default, c.fx * std::abs(xy.x() - default_iterations[i].x));
  }
  // What the 5 iterations of cv::undistortPoints' default leave at the corners (documented in
  // radtan_camera.h): not far, but not exact either.
  EXPECT_GT(worst_default, 0.01);
  EXPECT_LT(worst_default, 5.0);
}

TEST(RadtanCamera, ZeroCoefficientsArePinhole) {
  const RadtanCamera c = SyntheticRig::EurocLike().cam0.WithoutDistortion();
  EXPECT_FALSE(c.HasDistortion());
  Eigen::Vector2d xy;
  ASSERT_TRUE(c.Undistort(10.0, 470.0, &xy));
  EXPECT_DOUBLE_EQ(xy.x(), (10.0 - c.cx) / c.fx);
  EXPECT_DOUBLE_EQ(xy.y(), (470.0 - c.cy) / c.fy);
  EXPECT_TRUE(c.Project({0.5, -0.2, 2.0})
                  .isApprox(Eigen::Vector2d(c.fx * 0.25 + c.cx, c.fy * -0.1 + c.cy), 1e-15));
}

TEST(RadtanCamera, RejectsUnusableValuesAndFoldedDistortion) {
  RadtanCamera c = SyntheticRig::EurocLike().cam0;
  EXPECT_NO_THROW(c.Validate("cam"));
  RadtanCamera bad = c;
  bad.fx = 0.0;
  EXPECT_THROW(bad.Validate("cam"), InputError);
  bad = c;
  bad.cx = 800.0;
  EXPECT_THROW(bad.Validate("cam"), InputError);
  bad = c;
  bad.k2 = std::nan("");
  EXPECT_THROW(bad.Validate("cam"), InputError);
  // A strong barrel without k2 folds back beyond r = 1 / sqrt(3 |k1|): no inverse at a corner.
  bad = c;
  bad.k1 = -0.6;
  bad.k2 = 0.0;
  Eigen::Vector2d xy;
  EXPECT_FALSE(bad.Undistort(0.0, 0.0, &xy));
}

}  // namespace
}  // namespace stereovo
