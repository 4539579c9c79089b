#include "core/io/stereo_rectifier.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace stereovo {

namespace {

// RectifyLeftPoint's undistortion of radial-tangential lenses: at most this many iterations,
// stopping once the re-distorted point is this close to the raw pixel.
constexpr int kUndistortIterations = 100;
constexpr double kUndistortTolerancePx = 1e-9;

cv::Mat CameraMatrix(const CameraCalibration& c) {
  return (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
}

cv::Mat Coefficients(const CameraCalibration& c) {
  if (c.distortion == DistortionModel::kNone) return cv::Mat::zeros(1, 4, CV_64F);
  cv::Mat d(1, static_cast<int>(c.coefficients.size()), CV_64F);
  for (size_t i = 0; i < c.coefficients.size(); ++i)
    d.at<double>(0, static_cast<int>(i)) = c.coefficients[i];
  return d;
}

cv::Mat ToCv(const Eigen::MatrixXd& m) {
  cv::Mat out(static_cast<int>(m.rows()), static_cast<int>(m.cols()), CV_64F);
  for (int r = 0; r < out.rows; ++r) {
    for (int c = 0; c < out.cols; ++c) out.at<double>(r, c) = m(r, c);
  }
  return out;
}

}  // namespace

void StereoRectifier::UsePublished(const PublishedRectification& published,
                                   const std::string& source) {
  const StereoRig& rig = rig_;
  const cv::Size size(published.width, published.height);
  R1_ = ToCv(published.R_left);
  P1_ = ToCv(published.P_left);
  try {
    cv::initUndistortRectifyMap(CameraMatrix(rig.cam0), Coefficients(rig.cam0), R1_, P1_, size,
                                CV_16SC2, map_left_[0], map_left_[1]);
    cv::initUndistortRectifyMap(CameraMatrix(rig.cam1), Coefficients(rig.cam1),
                                ToCv(published.R_right), ToCv(published.P_right), size, CV_16SC2,
                                map_right_[0], map_right_[1]);
  } catch (const cv::Exception& e) {
    ThrowInputError(source, 0, "rectification maps failed: " + e.err);
  }
  camera_ = PublishedCamera(published, source + " (rectified)");
  T_cam0_rect_ = PublishedLeftToFirst(published);
}

StereoRectifier::StereoRectifier(const StereoRig& rig, const std::string& source) : rig_(rig) {
  rig.Validate(source);
  if (rig.rectification) {
    UsePublished(*rig.rectification, source);
    return;
  }
  const cv::Size size(rig.cam0.width, rig.cam0.height);
  // OpenCV wants the transform from cam0 into cam1: x1 = R x0 + T.
  const Pose T_cam1_cam0 = rig.T_cam0_cam1.inverse();
  cv::Mat R(3, 3, CV_64F), T(3, 1, CV_64F);
  for (int r = 0; r < 3; ++r) {
    T.at<double>(r) = T_cam1_cam0.translation()(r);
    for (int c = 0; c < 3; ++c) R.at<double>(r, c) = T_cam1_cam0.linear()(r, c);
  }
  const cv::Mat K0 = CameraMatrix(rig.cam0), K1 = CameraMatrix(rig.cam1);
  const cv::Mat D0 = Coefficients(rig.cam0), D1 = Coefficients(rig.cam1);
  cv::Mat R2, P2, Q;
  const bool fisheye = rig.cam0.distortion == DistortionModel::kEquidistant ||
                       rig.cam1.distortion == DistortionModel::kEquidistant;
  if (fisheye && (rig.cam0.distortion != rig.cam1.distortion)) {
    ThrowInputError(source, 0,
                    "one camera is equidistant and the other is not: both must use one model");
  }
  try {
    if (fisheye) {
      cv::fisheye::stereoRectify(K0, D0, K1, D1, size, R, T, R1_, R2, P1_, P2, Q,
                                 cv::CALIB_ZERO_DISPARITY, size, 0.0, 1.0);
      cv::fisheye::initUndistortRectifyMap(K0, D0, R1_, P1_, size, CV_16SC2, map_left_[0],
                                           map_left_[1]);
      cv::fisheye::initUndistortRectifyMap(K1, D1, R2, P2, size, CV_16SC2, map_right_[0],
                                           map_right_[1]);
    } else {
      cv::stereoRectify(K0, D0, K1, D1, size, R, T, R1_, R2, P1_, P2, Q, cv::CALIB_ZERO_DISPARITY,
                        0.0, size);
      cv::initUndistortRectifyMap(K0, D0, R1_, P1_, size, CV_16SC2, map_left_[0], map_left_[1]);
      cv::initUndistortRectifyMap(K1, D1, R2, P2, size, CV_16SC2, map_right_[0], map_right_[1]);
    }
  } catch (const cv::Exception& e) {
    ThrowInputError(source, 0, "stereo rectification failed: " + e.err);
  }
  camera_.fx = P1_.at<double>(0, 0);
  camera_.fy = P1_.at<double>(1, 1);
  camera_.cx = P1_.at<double>(0, 2);
  camera_.cy = P1_.at<double>(1, 2);
  // P2 = [f 0 cx -f*b; ...]: the right camera sits b metres along the rectified x axis.
  camera_.baseline = -P2.at<double>(0, 3) / P2.at<double>(0, 0);
  camera_.width = size.width;
  camera_.height = size.height;
  camera_.Validate(source + " (rectified)");
  Eigen::Matrix3d R1;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R1(r, c) = R1_.at<double>(r, c);
  }
  T_cam0_rect_.linear() = NearestRotation(R1.transpose());
  T_cam0_rect_.translation().setZero();
}

void StereoRectifier::Rectify(const cv::Mat& raw_left, const cv::Mat& raw_right, cv::Mat* left,
                              cv::Mat* right) const {
  cv::remap(raw_left, *left, map_left_[0], map_left_[1], cv::INTER_LINEAR, cv::BORDER_CONSTANT);
  cv::remap(raw_right, *right, map_right_[0], map_right_[1], cv::INTER_LINEAR, cv::BORDER_CONSTANT);
}

Eigen::Vector2d StereoRectifier::RectifyLeftPoint(double u, double v) const {
  std::vector<cv::Point2d> in{{u, v}}, out;
  const cv::Mat K0 = CameraMatrix(rig_.cam0), D0 = Coefficients(rig_.cam0);
  if (rig_.cam0.distortion == DistortionModel::kEquidistant) {
    cv::fisheye::undistortPoints(in, out, K0, D0, R1_, P1_);
  } else {
    // cv::undistortPoints' default stops after 5 fixed-point iterations, 0.29 px short near the
    // corners of EuRoC's lenses; iterate until the point re-distorts onto (u, v) instead.
    const cv::TermCriteria until_exact(cv::TermCriteria::COUNT + cv::TermCriteria::EPS,
                                       kUndistortIterations, kUndistortTolerancePx);
    cv::undistortPoints(in, out, K0, D0, R1_, P1_, until_exact);
  }
  return {out[0].x, out[0].y};
}

}  // namespace stereovo
