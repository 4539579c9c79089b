#pragma once

#include <string>

#include <Eigen/Core>

namespace stereovo {

// A raw (unrectified) pinhole camera with OpenCV's radial-tangential distortion, the model of
// cv::projectPoints, cv::undistortPoints and cv::initUndistortRectifyMap with the four
// coefficients (k1, k2, p1, p2): a point with normalised coordinates (x, y) = (X / Z, Y / Z)
// appears at pixel (fx x_d + cx, fy y_d + cy), where with r^2 = x^2 + y^2
//   x_d = x (1 + k1 r^2 + k2 r^4) + 2 p1 x y + p2 (r^2 + 2 x^2)
//   y_d = y (1 + k1 r^2 + k2 r^4) + p1 (r^2 + 2 y^2) + 2 p2 x y.
// All coefficients zero is the plain pinhole camera.
struct RadtanCamera {
  double fx = 0.0, fy = 0.0, cx = 0.0, cy = 0.0;
  double k1 = 0.0, k2 = 0.0, p1 = 0.0, p2 = 0.0;
  int width = 0, height = 0;

  // (x_d, y_d) of the normalised point (x, y), and optionally the 2x2 Jacobian d(x_d, y_d) /
  // d(x, y).
  Eigen::Vector2d Distort(const Eigen::Vector2d& xy, Eigen::Matrix2d* jacobian = nullptr) const;
  // Pixel of a point in the camera frame (z > 0 expected).
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  // The normalised (x, y) that Project() maps to pixel (u, v): the distortion inverted by
  // Newton's method to the last bits (not cv::undistortPoints' default of 5 fixed-point
  // iterations, which leaves up to a few tenths of a pixel at EuRoC's image corners). Returns
  // false when the iteration does not converge (no usable inverse there).
  bool Undistort(double u, double v, Eigen::Vector2d* xy) const;

  bool HasDistortion() const { return k1 != 0.0 || k2 != 0.0 || p1 != 0.0 || p2 != 0.0; }
  RadtanCamera WithoutDistortion() const;

  // Throws InputError naming `source` for non-positive or non-finite intrinsics, an image size
  // outside [16, 16384], a principal point outside the image or non-finite coefficients.
  void Validate(const std::string& source) const;
};

}  // namespace stereovo
