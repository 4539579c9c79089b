#pragma once

#include <array>
#include <vector>

#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "core/util/enum_names.h"

namespace stereovo {

// orb: OpenCV ORB | sift | fast_orb: grid-bucketed FAST on an own pyramid + ORB descriptors.
enum class FeatureType { kOrb, kSift, kFastOrb };
constexpr std::array<EnumName<FeatureType>, 3> EnumNames(FeatureType) {
  return {{{FeatureType::kOrb, "orb"},
           {FeatureType::kSift, "sift"},
           {FeatureType::kFastOrb, "fast_orb"}}};
}

// fast_orb: how the pyramid levels FAST runs on are made. cascade: each level shrunk from the one
// before by scale_factor (bilinear), as OpenCV's ORB does, so the coarse levels are smoothed on
// the way | direct: each level shrunk straight from the image, whose coarse levels are aliased
// (their keypoints follow the image's motion only in part; docs/measurements.md, "An
// anti-aliased pyramid") | auto: the odometry picks per mode (OdometryOptions::Resolved: direct
// in pnp, cascade in ba; "Real clips decide the pnp defaults"); elsewhere cascade.
enum class PyramidMethod { kAuto, kCascade, kDirect };
constexpr std::array<EnumName<PyramidMethod>, 3> EnumNames(PyramidMethod) {
  return {{{PyramidMethod::kAuto, "auto"},
           {PyramidMethod::kCascade, "cascade"},
           {PyramidMethod::kDirect, "direct"}}};
}

struct FeatureOptions {
  FeatureType type = FeatureType::kFastOrb;
  int max_features = 2000;    // per image, after bucketing
  double scale_factor = 1.2;  // image pyramid (orb, fast_orb)
  int levels = 8;
  PyramidMethod pyramid = PyramidMethod::kAuto;  // fast_orb
  int fast_threshold = 20;                       // orb, fast_orb
  int min_fast_threshold = 7;  // fast_orb: retried in cells where the first pass finds nothing
  int grid_cols = 16;          // bucketing grid: features are spread over the image
  int grid_rows = 6;
  int border_px = 16;  // keypoints closer to the image border are dropped
  // Width of the strip that the other camera does not see (left image: left strip, right image:
  // right strip); features there cannot be stereo matched and are masked out.
  int overlap_margin_px = 32;
  // Keypoints are detected in the image rows [row_begin, row_end) only (row_end 0: to the last
  // row), e.g. to leave out a vehicle's hood; calib-check also checks the offset per half image.
  int row_begin = 0;
  int row_end = 0;

  void Validate() const;
  bool binary() const { return type != FeatureType::kSift; }
};

enum class CameraSide { kLeft, kRight };

// Keypoints with descriptors (one row each, CV_8U for binary, CV_32F for SIFT).
struct FeatureSet {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  size_t size() const { return keypoints.size(); }
};

// Detects and describes features with bucketing over a grid, masking the strip of the image the
// other camera does not see. Deterministic for a given image.
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options);
  FeatureSet Extract(const cv::Mat& image, CameraSide side) const;
  const FeatureOptions& options() const { return options_; }

 private:
  std::vector<cv::KeyPoint> DetectFastPyramid(const cv::Mat& image, const cv::Rect& roi) const;
  FeatureOptions options_;
  cv::Ptr<cv::Feature2D> detector_;
  cv::Ptr<cv::Feature2D> describer_;
};

// Full-resolution position of pixel (x, y) of a pyramid level of size `level` that cv::resize
// made from an image of size `image`: level pixel x covers [x sx, (x + 1) sx) with the level's
// own ratio sx = image.width / level.width (not the nominal scale: the level size is rounded).
cv::Point2f LevelToImage(float x, float y, const cv::Size& level, const cv::Size& image);

// Keeps the strongest keypoints spread over a grid: each cell keeps its best ones, the global
// quota `max_keypoints` is shared evenly, unused quota goes to the strongest of the rest.
std::vector<cv::KeyPoint> BucketKeypoints(const std::vector<cv::KeyPoint>& keypoints,
                                          const cv::Size& image_size, int grid_cols, int grid_rows,
                                          int max_keypoints);

}  // namespace stereovo
