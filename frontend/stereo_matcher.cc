#include "frontend/stereo_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "frontend/row_alignment.h"

namespace stereovo {

void StereoOptions::Validate() const {
  if (!(row_tolerance_px >= 0.0 && row_tolerance_px <= 20.0)) {
    ThrowOptionError(&row_tolerance_px, "must be in [0, 20]");
  }
  if (!(min_disparity_px > 0.0 && min_disparity_px < max_disparity_px)) {
    ThrowOptionError(&min_disparity_px, "must be > 0 and below {other}", &max_disparity_px);
  }
  if (!(max_disparity_px <= 1000.0)) ThrowOptionError(&max_disparity_px, "must be <= 1000");
  if (max_descriptor_distance < 1 || max_descriptor_distance > 256) {
    ThrowOptionError(&max_descriptor_distance, "must be in [1, 256]");
  }
  if (!(max_descriptor_distance_l2 > 0.0)) {
    ThrowOptionError(&max_descriptor_distance_l2, "must be positive");
  }
  if (!(ratio > 0.0 && ratio <= 1.0)) ThrowOptionError(&ratio, "must be in (0, 1]");
  if (patch_radius < 1 || patch_radius > 15) ThrowOptionError(&patch_radius, "must be in [1, 15]");
  if (!(max_depth_baselines > 1.0 && max_depth_baselines <= 10000.0)) {
    ThrowOptionError(&max_depth_baselines, "must be in (1, 10000]");
  }
  if (dense_block_size < 3 || dense_block_size > 31 || dense_block_size % 2 == 0) {
    ThrowOptionError(&dense_block_size, "must be odd and in [3, 31]");
  }
}

int StereoFeatures::CountWithDepth() const {
  return static_cast<int>(
      std::count_if(u_right.begin(), u_right.end(), [](float u) { return u >= 0.0f; }));
}

double DescriptorDistance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b) {
  if (a.type() == CV_8U) {
    return cv::hal::normHamming(a.ptr<uchar>(row_a), b.ptr<uchar>(row_b), a.cols);
  }
  const float* pa = a.ptr<float>(row_a);
  const float* pb = b.ptr<float>(row_b);
  double s = 0.0;
  for (int i = 0; i < a.cols; ++i) {
    const double d = pa[i] - pb[i];
    s += d * d;
  }
  return std::sqrt(s);
}

StereoMatcher::StereoMatcher(const StereoCamera& camera, const StereoOptions& options, bool binary)
    : camera_(camera), options_(options), binary_(binary) {
  options_.Validate();
}

StereoFeatures StereoMatcher::Match(const cv::Mat& left_image, const cv::Mat& right_image,
                                    FeatureSet left, const FeatureSet& right) const {
  StereoFeatures out;
  out.left = std::move(left);
  out.u_right.assign(out.left.size(), -1.0f);
  if (options_.method == StereoMethod::kSparse) {
    MatchSparse(left_image, right_image, right, &out);
  } else {
    MatchDense(left_image, right_image, &out);
  }
  Triangulate(&out);
  return out;
}

void StereoMatcher::MatchSparse(const cv::Mat& left_image, const cv::Mat& right_image,
                                const FeatureSet& right, StereoFeatures* out) const {
  const int rows = left_image.rows;
  // Right keypoints indexed by every image row their tolerance band covers.
  std::vector<std::vector<int>> by_row(rows);
  for (int j = 0; j < static_cast<int>(right.size()); ++j) {
    const cv::KeyPoint& kp = right.keypoints[j];
    const double tol = options_.row_tolerance_px * std::pow(1.2, kp.octave);
    const int r0 = std::max(0, static_cast<int>(std::floor(kp.pt.y - tol)));
    const int r1 = std::min(rows - 1, static_cast<int>(std::ceil(kp.pt.y + tol)));
    for (int r = r0; r <= r1; ++r) by_row[r].push_back(j);
  }
  const double max_dist =
      binary_ ? options_.max_descriptor_distance : options_.max_descriptor_distance_l2;
  const FeatureSet& left = out->left;
  for (int i = 0; i < static_cast<int>(left.size()); ++i) {
    const cv::KeyPoint& kl = left.keypoints[i];
    const int row = std::clamp(static_cast<int>(std::lround(kl.pt.y)), 0, rows - 1);
    double best = std::numeric_limits<double>::max();
    double second = best;
    int best_j = -1;
    for (int j : by_row[row]) {
      const cv::KeyPoint& kr = right.keypoints[j];
      if (std::abs(kr.octave - kl.octave) > 1) continue;
      const double d = kl.pt.x - kr.pt.x + camera_.right_cx_offset;
      if (d < options_.min_disparity_px || d > options_.max_disparity_px) continue;
      const double dist = DescriptorDistance(left.descriptors, i, right.descriptors, j);
      if (dist < best) {
        second = best;
        best = dist;
        best_j = j;
      } else if (dist < second) {
        second = dist;
      }
    }
    if (best_j < 0 || best > max_dist) continue;
    if (second < std::numeric_limits<double>::max() && best > options_.ratio * second) continue;
    float u_r = right.keypoints[best_j].pt.x;
    if (options_.subpixel && !RefineSubpixel(left_image, right_image, kl, &u_r)) continue;
    const double d = kl.pt.x - u_r + camera_.right_cx_offset;
    if (d < options_.min_disparity_px || d > options_.max_disparity_px) continue;
    // As if the right principal point were the left one's (camera.h).
    const float u_right = u_r - static_cast<float>(camera_.right_cx_offset);
    if (u_right >= 0.0f) out->u_right[i] = u_right;
  }
}

bool StereoMatcher::RefineSubpixel(const cv::Mat& left_image, const cv::Mat& right_image,
                                   const cv::KeyPoint& kp, float* u_right) const {
  // SAD on the full-resolution image around the keypoint, searched +-window px along the row.
  const int w = options_.patch_radius;
  const int window = 5;
  const int ul = static_cast<int>(std::lround(kp.pt.x));
  const int v = static_cast<int>(std::lround(kp.pt.y));
  const int ur0 = static_cast<int>(std::lround(*u_right));
  if (v - w < 0 || v + w >= left_image.rows || ul - w < 0 || ul + w >= left_image.cols)
    return false;
  if (ur0 - w - window < 0 || ur0 + w + window >= right_image.cols) return false;
  // Remove the patch mean (robust to left/right gain differences).
  auto patch_sad = [&](int ur, float mean_l, float mean_r) {
    float sad = 0.0f;
    for (int dy = -w; dy <= w; ++dy) {
      const uchar* pl = left_image.ptr<uchar>(v + dy) + ul - w;
      const uchar* pr = right_image.ptr<uchar>(v + dy) + ur - w;
      for (int dx = 0; dx <= 2 * w; ++dx) sad += std::abs((pl[dx] - mean_l) - (pr[dx] - mean_r));
    }
    return sad;
  };
  auto patch_mean = [&](const cv::Mat& img, int u) {
    int s = 0;
    for (int dy = -w; dy <= w; ++dy) {
      const uchar* p = img.ptr<uchar>(v + dy) + u - w;
      for (int dx = 0; dx <= 2 * w; ++dx) s += p[dx];
    }
    return static_cast<float>(s) / static_cast<float>((2 * w + 1) * (2 * w + 1));
  };
  const float mean_l = patch_mean(left_image, ul);
  float costs[2 * window + 1];
  int best = 0;
  for (int k = -window; k <= window; ++k) {
    costs[k + window] = patch_sad(ur0 + k, mean_l, patch_mean(right_image, ur0 + k));
    if (costs[k + window] < costs[best]) best = k + window;
  }
  if (best == 0 || best == 2 * window) return false;
  const float c0 = costs[best - 1];
  const float c1 = costs[best];
  const float c2 = costs[best + 1];
  const float denom = 2.0f * (c0 + c2 - 2.0f * c1);
  if (denom <= 0.0f) return false;
  const float delta = (c0 - c2) / denom;
  if (delta < -1.0f || delta > 1.0f) return false;
  float column = static_cast<float>(ur0 + (best - window) + delta);  // of the left pixel ul
  if (options_.subpixel_method != SubpixelMethod::kParabola) {
    RowAlignmentOptions align;
    align.patch_radius = w;
    if (!AlignAlongRow(left_image, right_image, ul, v, align, &column)) return false;
  }
  // The refined column of the right match for the left keypoint's exact position.
  *u_right = column + (kp.pt.x - static_cast<float>(ul));
  return true;
}

cv::Mat StereoMatcher::DenseDisparity(const cv::Mat& left_image, const cv::Mat& right_image) const {
  // The search range in image columns: the disparity range moved by the principal point offset.
  const double offset = camera_.right_cx_offset;
  const int min_disp =
      std::min(0, static_cast<int>(std::floor(options_.min_disparity_px - offset)));
  const int span = static_cast<int>(options_.max_disparity_px - offset) - min_disp;
  const int num_disp = ((std::max(span, 1) + 15) / 16) * 16;
  const int block = options_.dense_block_size;
  cv::Mat disp16;
  if (options_.method == StereoMethod::kBm) {
    auto bm = cv::StereoBM::create(num_disp, block);
    bm->setMinDisparity(min_disp);
    bm->setUniquenessRatio(10);
    bm->setTextureThreshold(10);
    bm->setSpeckleWindowSize(100);
    bm->setSpeckleRange(2);
    bm->compute(left_image, right_image, disp16);
  } else {
    auto sgbm =
        cv::StereoSGBM::create(min_disp, num_disp, block, 8 * block * block, 32 * block * block, 1,
                               63, 10, 100, 2, cv::StereoSGBM::MODE_SGBM);
    sgbm->compute(left_image, right_image, disp16);
  }
  cv::Mat disp;
  // Fixed point with 4 fractional bits; invalid pixels hold (min_disp - 1) * 16, which stays
  // below stereo.min_disparity_px after the offset.
  disp16.convertTo(disp, CV_32F, 1.0 / 16.0, offset);
  return disp;
}

void StereoMatcher::MatchDense(const cv::Mat& left_image, const cv::Mat& right_image,
                               StereoFeatures* out) const {
  const cv::Mat disp = DenseDisparity(left_image, right_image);
  for (size_t i = 0; i < out->left.size(); ++i) {
    const cv::Point2f& p = out->left.keypoints[i].pt;
    const int u = static_cast<int>(std::lround(p.x));
    const int v = static_cast<int>(std::lround(p.y));
    if (u < 0 || v < 0 || u >= disp.cols || v >= disp.rows) continue;
    const float d = disp.at<float>(v, u);
    // Invalid pixels lie below min_disparity_px; very small disparities are useless.
    if (!(d >= options_.min_disparity_px) || d > options_.max_disparity_px) continue;
    out->u_right[i] = p.x - d;
  }
}

void StereoMatcher::Triangulate(StereoFeatures* out) const {
  TriangulateStereoFeatures(camera_, options_.max_depth_baselines, out);
}

void TriangulateStereoFeatures(const StereoCamera& camera, double max_depth_baselines,
                               StereoFeatures* features) {
  const double max_depth = max_depth_baselines * camera.baseline;
  features->points.assign(features->left.size(), Eigen::Vector3d::Zero());
  features->trusted.assign(features->left.size(), false);
  for (size_t i = 0; i < features->left.size(); ++i) {
    if (features->u_right[i] < 0.0f) continue;
    const cv::Point2f& p = features->left.keypoints[i].pt;
    const double d = p.x - features->u_right[i];
    if (!(d > 0.0)) {
      features->u_right[i] = -1.0f;
      continue;
    }
    features->points[i] = camera.Triangulate(p.x, p.y, d);
    features->trusted[i] = features->points[i].z() <= max_depth;
  }
}

StereoFeatures CorrectDisparityOffset(const StereoFeatures& features, double offset_px,
                                      const StereoCamera& camera, double max_depth_baselines) {
  return CorrectDisparityOffset(features, std::vector<double>(features.size(), offset_px), camera,
                                max_depth_baselines);
}

StereoFeatures CorrectDisparityOffset(const StereoFeatures& features,
                                      const std::vector<double>& offsets_px,
                                      const StereoCamera& camera, double max_depth_baselines) {
  StereoFeatures corrected = features;
  for (size_t i = 0; i < corrected.u_right.size(); ++i) {
    float& u_right = corrected.u_right[i];
    if (u_right >= 0.0f) u_right = std::max(-1.0f, u_right + static_cast<float>(offsets_px[i]));
  }
  TriangulateStereoFeatures(camera, max_depth_baselines, &corrected);
  return corrected;
}

}  // namespace stereovo
