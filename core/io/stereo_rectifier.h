#pragma once

#include <string>

#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/io/stereo_rig.h"

namespace stereovo {

// Rectification of a raw stereo rig: cv::stereoRectify (cv::fisheye::stereoRectify for
// equidistant lenses) once, with both rectified cameras sharing the focal length and principal
// point (CALIB_ZERO_DISPARITY) and the image cropped to valid pixels (alpha 0), then the two
// initUndistortRectifyMap tables, applied to every pair by Rectify() (cv::remap, bilinear).
// A rig with a published rectification (StereoRig::rectification, KITTI raw) is rectified by
// its R and P into its size instead, and the poses are those of the rectification's reference
// camera (KITTI: the rectified camera 00, as the dataset's ground truth; PublishedLeftToFirst).
class StereoRectifier {
 public:
  // Throws InputError naming `source` when the rig is unusable or OpenCV cannot rectify it.
  StereoRectifier(const StereoRig& rig, const std::string& source);

  // The rectified pair's camera (image size unchanged).
  const StereoCamera& camera() const { return camera_; }
  // Maps rectified left-camera coordinates into the raw cam0 frame: a pure rotation (R1^T).
  const Pose& T_cam0_rect() const { return T_cam0_rect_; }
  // Remaps a raw pair (8-bit gray, the rig's resolution) into rectified images.
  void Rectify(const cv::Mat& raw_left, const cv::Mat& raw_right, cv::Mat* left,
               cv::Mat* right) const;
  // Where raw left pixel (u, v) lands in the rectified left image (for tests and checks).
  Eigen::Vector2d RectifyLeftPoint(double u, double v) const;

 private:
  void UsePublished(const PublishedRectification& published, const std::string& source);

  StereoRig rig_;
  StereoCamera camera_;
  Pose T_cam0_rect_ = Pose::Identity();
  cv::Mat R1_, P1_;
  cv::Mat map_left_[2], map_right_[2];  // CV_16SC2 + CV_16UC1 fixed-point tables
};

}  // namespace stereovo
