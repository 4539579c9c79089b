#pragma once

#include <string>

#include <Eigen/Core>

namespace stereovo {

// A rectified stereo pair: identical pinhole intrinsics for both cameras, the right camera
// displaced by `baseline` metres along the left camera's x axis.
struct StereoCamera {
  double fx = 0.0;
  double fy = 0.0;
  double cx = 0.0;
  double cy = 0.0;
  double baseline = 0.0;  // metres, positive
  // The right camera's principal point column minus the left one's (KITTI P1[0][2] - P0[0][2]),
  // px; 0 for a pair rectified to zero disparity at infinity. The stereo matcher subtracts it
  // from the right image's columns, so that everything after it sees equal principal points
  // (u_right = u_left - fx * baseline / z).
  double right_cx_offset = 0.0;
  int width = 0;  // pixels; 0 until the image size is known
  int height = 0;

  // Throws InputError naming `source` when a value is unusable: non-positive focal length or
  // baseline, or (when the size is known) a principal point outside the image.
  void Validate(const std::string& source) const;

  // Left-image pixel of a point in the left camera frame (z > 0 expected).
  Eigen::Vector2d Project(const Eigen::Vector3d& p) const;
  // (u_left, v, u_right) of a point in the left camera frame.
  Eigen::Vector3d ProjectStereo(const Eigen::Vector3d& p) const;
  // Point in the left camera frame seen at left pixel (u, v) with the given depth.
  Eigen::Vector3d BackProject(double u, double v, double depth) const;
  // z = f * b / d. Requires disparity > 0.
  double DepthFromDisparity(double disparity) const { return fx * baseline / disparity; }
  // Point in the left camera frame from a left pixel and its disparity (> 0).
  Eigen::Vector3d Triangulate(double u, double v, double disparity) const {
    return BackProject(u, v, DepthFromDisparity(disparity));
  }
  bool InImage(double u, double v, double margin = 0.0) const {
    return u >= margin && v >= margin && u <= width - 1 - margin && v <= height - 1 - margin;
  }
};

}  // namespace stereovo
