#pragma once

#include <cstdint>
#include <vector>

#include <opencv2/core.hpp>

#include "frontend/map_point.h"
#include "frontend/stereo_matcher.h"

namespace stereovo {

// What the loop closer keeps of a keyframe: the input frame it was made from and its strongest
// features with depth, compactly (floats), so that a long drive's keyframes fit in memory:
// 600 ORB features take 34 KB per keyframe.
struct LoopKeyframe {
  struct Feature {
    float u = 0.0f, v = 0.0f;            // left image keypoint
    float u_right = 0.0f;                // right image column (the disparity-corrected one)
    float u_right_measured = 0.0f;       // ... as the camera took it (for the refinement)
    float x = 0.0f, y = 0.0f, z = 0.0f;  // stereo point in this camera's frame
    uint8_t octave = 0;
  };
  int frame = 0;
  std::vector<Feature> features;
  cv::Mat descriptors;  // one row per feature

  // The features as stereo points of this camera's frame, for matching another keyframe to them.
  std::vector<MapPoint> Points() const;
  // The features as a frame's stereo features (without the ones the verification does not use).
  StereoFeatures Features() const;
};

// Keeps `max_features` features with depth of `features` (the strongest by detector response;
// ties in feature order). `applied_offsets_px`: the disparity offset correction each feature's
// u_right carries (WindowMap::AddKeyframe), if any.
LoopKeyframe MakeLoopKeyframe(int frame, const StereoFeatures& features, int max_features,
                              const std::vector<double>* applied_offsets_px = nullptr);

}  // namespace stereovo
