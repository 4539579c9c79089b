#include "frontend/feature_extractor.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace stereovo {

void FeatureOptions::Validate() const {
  if (max_features < 50 || max_features > 100000) {
    ThrowOptionError(&max_features, "must be in [50, 100000]");
  }
  if (!(scale_factor > 1.0 && scale_factor <= 2.0)) {
    ThrowOptionError(&scale_factor, "must be in (1, 2]");
  }
  if (levels < 1 || levels > 16) ThrowOptionError(&levels, "must be in [1, 16]");
  if (fast_threshold < 1 || fast_threshold > 200) {
    ThrowOptionError(&fast_threshold, "must be in [1, 200]");
  }
  if (min_fast_threshold < 1 || min_fast_threshold > fast_threshold) {
    ThrowOptionError(&min_fast_threshold, "must be in [1, {other}]", &fast_threshold);
  }
  if (grid_cols < 1 || grid_cols > 100) ThrowOptionError(&grid_cols, "must be in [1, 100]");
  if (grid_rows < 1 || grid_rows > 100) ThrowOptionError(&grid_rows, "must be in [1, 100]");
  if (border_px < 0 || border_px > 200) ThrowOptionError(&border_px, "must be in [0, 200]");
  if (overlap_margin_px < 0 || overlap_margin_px > 1000) {
    ThrowOptionError(&overlap_margin_px, "must be in [0, 1000]");
  }
  if (row_begin < 0 || row_begin > 100000) ThrowOptionError(&row_begin, "must be in [0, 100000]");
  if (row_end != 0 && (row_end <= row_begin || row_end > 100000)) {
    ThrowOptionError(&row_end, "must be 0 (the last row) or in ({other}, 100000]", &row_begin);
  }
}

std::vector<cv::KeyPoint> BucketKeypoints(const std::vector<cv::KeyPoint>& keypoints,
                                          const cv::Size& image_size, int grid_cols, int grid_rows,
                                          int max_keypoints) {
  if (static_cast<int>(keypoints.size()) <= max_keypoints) return keypoints;
  const int cells = grid_cols * grid_rows;
  std::vector<std::vector<int>> cell_members(cells);
  for (int i = 0; i < static_cast<int>(keypoints.size()); ++i) {
    const cv::Point2f& p = keypoints[i].pt;
    const int cx =
        std::clamp(static_cast<int>(p.x * grid_cols / image_size.width), 0, grid_cols - 1);
    const int cy =
        std::clamp(static_cast<int>(p.y * grid_rows / image_size.height), 0, grid_rows - 1);
    cell_members[cy * grid_cols + cx].push_back(i);
  }
  // Strongest first within each cell; ties broken by index for determinism.
  auto stronger = [&](int a, int b) {
    if (keypoints[a].response != keypoints[b].response) {
      return keypoints[a].response > keypoints[b].response;
    }
    return a < b;
  };
  // `stronger` is a strict total order, so the selected sets are unique: selecting with
  // nth_element keeps exactly what full sorting would, at linear cost.
  auto keep_strongest = [&](std::vector<int>* v, size_t count) {
    if (v->size() <= count) return;
    std::nth_element(v->begin(), v->begin() + static_cast<long>(count), v->end(), stronger);
    v->resize(count);
  };
  const size_t quota = static_cast<size_t>(std::max(1, max_keypoints / cells));
  std::vector<int> kept;
  std::vector<int> rest;
  for (auto& m : cell_members) {
    if (m.size() > quota) {
      std::nth_element(m.begin(), m.begin() + static_cast<long>(quota), m.end(), stronger);
    }
    for (size_t j = 0; j < m.size(); ++j) (j < quota ? kept : rest).push_back(m[j]);
  }
  if (static_cast<int>(kept.size()) > max_keypoints) {
    keep_strongest(&kept, static_cast<size_t>(max_keypoints));
  } else {
    const size_t extra = std::min(rest.size(), static_cast<size_t>(max_keypoints) - kept.size());
    keep_strongest(&rest, extra);
    kept.insert(kept.end(), rest.begin(), rest.end());
  }
  std::sort(kept.begin(), kept.end());
  std::vector<cv::KeyPoint> out;
  out.reserve(kept.size());
  for (int i : kept) out.push_back(keypoints[i]);
  return out;
}

FeatureExtractor::FeatureExtractor(const FeatureOptions& options) : options_(options) {
  options_.Validate();
  if (options_.type == FeatureType::kSift) {
    // Detect more than needed so bucketing can spread them.
    detector_ = cv::SIFT::create(options_.max_features * 2);
    describer_ = detector_;
  } else {
    // ORB's own detector over-detects, bucketing keeps max_features spread over the image.
    auto orb = cv::ORB::create(options_.max_features * 2, static_cast<float>(options_.scale_factor),
                               options_.levels, 31, 0, 2, cv::ORB::HARRIS_SCORE, 31,
                               options_.fast_threshold);
    detector_ = orb;
    describer_ = orb;
  }
}

cv::Point2f LevelToImage(float x, float y, const cv::Size& level, const cv::Size& image) {
  const double sx = static_cast<double>(image.width) / level.width;
  const double sy = static_cast<double>(image.height) / level.height;
  return {static_cast<float>((x + 0.5) * sx - 0.5), static_cast<float>((y + 0.5) * sy - 0.5)};
}

std::vector<cv::KeyPoint> FeatureExtractor::DetectFastPyramid(const cv::Mat& image,
                                                              const cv::Rect& roi) const {
  // FAST on each pyramid level, cell by cell, with a lower threshold where a cell is empty;
  // keypoints carry octave, size and angle so ORB descriptors can be computed on them.
  std::vector<cv::KeyPoint> all;
  cv::Mat level_img = image;
  double scale = 1.0;
  const int levels = options_.levels;
  const int per_level_cells_x = options_.grid_cols;
  const int per_level_cells_y = options_.grid_rows;
  for (int level = 0; level < levels; ++level) {
    if (level > 0) {
      scale *= options_.scale_factor;
      // The size from the image's, so that both methods make the same sizes. Bilinear resizing
      // maps pixel centres, (x + 0.5) * ratio - 0.5, and such maps compose: a cascaded level's
      // pixel maps to the image by its size ratio to the image, as a direct one's.
      const cv::Size size(cvRound(image.cols / scale), cvRound(image.rows / scale));
      cv::Mat next;  // not in place: level_img may share the image's pixels
      cv::resize(options_.pyramid != PyramidMethod::kDirect ? level_img : image, next, size, 0, 0,
                 cv::INTER_LINEAR);
      level_img = next;
    }
    // The level's own ratios, not `scale`: its size is rounded (up to 0.25 % apart, 1.2 px at
    // the far edge of a KITTI image on level 6).
    const double sx = static_cast<double>(image.cols) / level_img.cols;
    const double sy = static_cast<double>(image.rows) / level_img.rows;
    const cv::Rect level_roi(cvRound(roi.x / sx), cvRound(roi.y / sy), cvRound(roi.width / sx),
                             cvRound(roi.height / sy));
    if (level_roi.width < 32 || level_roi.height < 32) break;
    const int cx = std::max(1, per_level_cells_x >> level);
    const int cy = std::max(1, per_level_cells_y >> (level / 2));
    for (int gy = 0; gy < cy; ++gy) {
      for (int gx = 0; gx < cx; ++gx) {
        const int x0 = level_roi.x + gx * level_roi.width / cx;
        const int x1 = level_roi.x + (gx + 1) * level_roi.width / cx;
        const int y0 = level_roi.y + gy * level_roi.height / cy;
        const int y1 = level_roi.y + (gy + 1) * level_roi.height / cy;
        // Pad by 3 px so FAST's circle sees the neighbours at the cell border.
        const cv::Rect cell(std::max(0, x0 - 3), std::max(0, y0 - 3),
                            std::min(level_img.cols, x1 + 3) - std::max(0, x0 - 3),
                            std::min(level_img.rows, y1 + 3) - std::max(0, y0 - 3));
        std::vector<cv::KeyPoint> kps;
        cv::FAST(level_img(cell), kps, options_.fast_threshold, true);
        if (kps.empty()) cv::FAST(level_img(cell), kps, options_.min_fast_threshold, true);
        for (cv::KeyPoint& kp : kps) {
          const float x = kp.pt.x + static_cast<float>(cell.x);
          const float y = kp.pt.y + static_cast<float>(cell.y);
          if (x < x0 || x >= x1 || y < y0 || y >= y1) continue;
          kp.pt = LevelToImage(x, y, level_img.size(), image.size());
          // The rounded level ROI can reach ~scale/2 px past the full-resolution ROI (the mask).
          if (kp.pt.x < roi.x || kp.pt.x >= roi.br().x || kp.pt.y < roi.y ||
              kp.pt.y >= roi.br().y) {
            continue;
          }
          kp.octave = level;
          kp.size = static_cast<float>(31.0 * scale);
          all.push_back(kp);
        }
      }
    }
  }
  return all;
}

FeatureSet FeatureExtractor::Extract(const cv::Mat& image, CameraSide side) const {
  const int b = options_.border_px;
  const int margin = options_.overlap_margin_px;
  const int x0 = b + (side == CameraSide::kLeft ? margin : 0);
  const int x1 = image.cols - b - (side == CameraSide::kRight ? margin : 0);
  const int y0 = std::max(b, options_.row_begin);
  const int y1 = std::min(image.rows - b, options_.row_end > 0 ? options_.row_end : image.rows);
  FeatureSet out;
  if (x1 - x0 < 32 || y1 - y0 < 32) return out;
  const cv::Rect roi(x0, y0, x1 - x0, y1 - y0);

  std::vector<cv::KeyPoint> kps;
  if (options_.type == FeatureType::kFastOrb) {
    kps = DetectFastPyramid(image, roi);
  } else {
    cv::Mat mask = cv::Mat::zeros(image.size(), CV_8U);
    mask(roi).setTo(255);
    detector_->detect(image, kps, mask);
  }
  kps = BucketKeypoints(kps, image.size(), options_.grid_cols, options_.grid_rows,
                        options_.max_features);
  describer_->compute(image, kps, out.descriptors);
  if (options_.type == FeatureType::kSift) {
    // SIFT packs octave, layer and scale into kp.octave; keep the octave only (the upsampled
    // octave -1 counts as 0), so that octave means the same for every detector.
    for (cv::KeyPoint& kp : kps) {
      int octave = kp.octave & 255;
      if (octave >= 128) octave -= 256;
      kp.octave = std::max(0, octave);
    }
  }
  out.keypoints = std::move(kps);
  if (out.descriptors.rows != static_cast<int>(out.keypoints.size())) out.keypoints.clear();
  return out;
}

}  // namespace stereovo
