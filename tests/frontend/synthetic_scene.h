#pragma once

// Synthetic images and cameras shared by the frontend tests. All randomness is seeded.

#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo::test {

// Blurred uniform noise stretched to [0, 255]: dense, non-repetitive texture with plenty of FAST
// corners and well-conditioned SAD costs.
inline cv::Mat MakeTexture(cv::Size size, uint64_t seed, double blur_sigma = 1.5) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> uniform(0.0f, 255.0f);
  cv::Mat noise(size, CV_32F);
  for (int y = 0; y < size.height; ++y) {
    float* row = noise.ptr<float>(y);
    for (int x = 0; x < size.width; ++x) row[x] = uniform(rng);
  }
  cv::Mat blurred;
  cv::GaussianBlur(noise, blurred, cv::Size(0, 0), blur_sigma);
  cv::Mat out;
  cv::normalize(blurred, out, 0.0, 255.0, cv::NORM_MINMAX, CV_8U);
  return out;
}

// The image content moved by `dx` pixels along x (negative: to the left), cropped to `width`
// columns. The source should be wider than `width` by more than |dx| so no border is sampled.
inline cv::Mat ShiftX(const cv::Mat& src, double dx, int width, int interpolation = cv::INTER_CUBIC) {
  const cv::Matx23d M(1.0, 0.0, dx, 0.0, 1.0, 0.0);
  cv::Mat warped;
  cv::warpAffine(src, warped, M, src.size(), interpolation, cv::BORDER_REFLECT101);
  return warped(cv::Rect(0, 0, width, src.rows)).clone();
}

inline StereoCamera MakeCamera(int width = 640, int height = 360, double f = 500.0,
                               double baseline = 0.5) {
  StereoCamera cam;
  cam.fx = f;
  cam.fy = f;
  cam.cx = (width - 1) / 2.0;
  cam.cy = (height - 1) / 2.0;
  cam.baseline = baseline;
  cam.width = width;
  cam.height = height;
  return cam;
}

inline double TranslationError(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm();
}

inline double RotationErrorDeg(const Pose& a, const Pose& b) {
  return RotationAngle(a.linear().transpose() * b.linear()) * 180.0 / 3.14159265358979323846;
}

template <typename T>
T Median(std::vector<T> v) {
  if (v.empty()) return T(0);
  const auto mid = v.begin() + static_cast<long>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace stereovo::test
