#pragma once

#include <array>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "core/geometry/camera.h"
#include "core/util/enum_names.h"
#include "frontend/feature_extractor.h"

namespace stereovo {

// sparse: descriptor matching along the rectified row | bm: StereoBM | sgbm: StereoSGBM.
enum class StereoMethod { kSparse, kBm, kSgbm };
constexpr std::array<EnumName<StereoMethod>, 3> EnumNames(StereoMethod) {
  return {{{StereoMethod::kSparse, "sparse"},
           {StereoMethod::kBm, "bm"},
           {StereoMethod::kSgbm, "sgbm"}}};
}

// sparse: how a match's right column is refined below a pixel. parabola: through three SAD costs
// of the integer search; align (default): from there, continuous alignment along the row
// (frontend/row_alignment.h), which does not lock disparities towards whole pixels: better on
// every band-limited input measured (anti-aliased renders, the 06 clip), worse on one-ray renders
// whose edges move in whole pixels (docs/measurements.md, "Sub-pixel stereo by row alignment").
// auto: the odometry picks per mode (OdometryOptions::Resolved: parabola in pnp, align in ba, as
// the real clips decided); elsewhere align.
enum class SubpixelMethod { kParabola, kAlign, kAuto };
constexpr std::array<EnumName<SubpixelMethod>, 3> EnumNames(SubpixelMethod) {
  return {{{SubpixelMethod::kParabola, "parabola"},
           {SubpixelMethod::kAlign, "align"},
           {SubpixelMethod::kAuto, "auto"}}};
}

struct StereoOptions {
  StereoMethod method = StereoMethod::kSparse;
  double row_tolerance_px = 2.0;  // sparse: |v_left - v_right| allowed, scaled by the octave
  double min_disparity_px = 1.0;
  double max_disparity_px = 160.0;
  int max_descriptor_distance = 60;  // binary (Hamming); SIFT uses max_descriptor_distance_l2
  double max_descriptor_distance_l2 = 250.0;
  double ratio = 0.9;    // best / second-best along the row (rejects repeated texture)
  bool subpixel = true;  // sparse: SAD patch search + parabola fit, then subpixel_method
  SubpixelMethod subpixel_method = SubpixelMethod::kAuto;
  int patch_radius = 3;
  // Depth limit for points trusted for translation, in baselines (ORB-SLAM2 uses 35-40).
  double max_depth_baselines = 40.0;
  int dense_block_size = 9;  // bm | sgbm

  void Validate() const;
};

// Stereo features of one frame: left keypoints and descriptors, with, for each left keypoint,
// the right-image column (or -1 when unmatched) and the triangulated point in the left frame.
struct StereoFeatures {
  double timestamp = 0.0;  // of the frame, seconds
  FeatureSet left;
  std::vector<float> u_right;           // -1: no stereo match
  std::vector<Eigen::Vector3d> points;  // valid where u_right >= 0
  std::vector<bool> trusted;            // depth within the trusted limit
  size_t size() const { return left.size(); }
  bool HasDepth(size_t i) const { return u_right[i] >= 0.0f; }
  int CountWithDepth() const;
};

// Matches left keypoints to right keypoints along the rectified row (sparse), or samples a dense
// disparity map (StereoBM / StereoSGBM) at the left keypoints, and triangulates z = f * b / d.
class StereoMatcher {
 public:
  StereoMatcher(const StereoCamera& camera, const StereoOptions& options, bool binary);

  StereoFeatures Match(const cv::Mat& left_image, const cv::Mat& right_image, FeatureSet left,
                       const FeatureSet& right) const;

  // Dense disparity in pixels (CV_32F; below stereo.min_disparity_px where invalid), corrected
  // for the camera's right_cx_offset.
  cv::Mat DenseDisparity(const cv::Mat& left_image, const cv::Mat& right_image) const;

 private:
  void MatchSparse(const cv::Mat& left_image, const cv::Mat& right_image, const FeatureSet& right,
                   StereoFeatures* out) const;
  void MatchDense(const cv::Mat& left_image, const cv::Mat& right_image, StereoFeatures* out) const;
  // Refines u_right by SAD patch search along the row; returns false when the minimum lies on
  // the search border (no reliable subpixel estimate).
  bool RefineSubpixel(const cv::Mat& left_image, const cv::Mat& right_image, const cv::KeyPoint& kp,
                      float* u_right) const;
  void Triangulate(StereoFeatures* out) const;

  StereoCamera camera_;
  StereoOptions options_;
  bool binary_;
};

// Triangulates every stereo match of `features` (z = f * b / d, d = u_left - u_right); a match
// with d <= 0 loses its depth. `trusted`: depth <= max_depth_baselines * baseline.
void TriangulateStereoFeatures(const StereoCamera& camera, double max_depth_baselines,
                               StereoFeatures* features);

// The features with every measured disparity corrected for a disparity offset (measured minus
// true disparity, px): d - offset_px, i.e. u_right + offset_px, and triangulated again.
StereoFeatures CorrectDisparityOffset(const StereoFeatures& features, double offset_px,
                                      const StereoCamera& camera, double max_depth_baselines);
// The same with an offset per feature (offsets_px[i] for feature i).
StereoFeatures CorrectDisparityOffset(const StereoFeatures& features,
                                      const std::vector<double>& offsets_px,
                                      const StereoCamera& camera, double max_depth_baselines);

// Distance between two descriptors (Hamming for CV_8U rows, L2 for CV_32F rows).
double DescriptorDistance(const cv::Mat& a, int row_a, const cv::Mat& b, int row_b);

}  // namespace stereovo
