#include "backend/loop_keyframes.h"

#include <algorithm>

namespace stereovo {

LoopKeyframe MakeLoopKeyframe(int frame, const StereoFeatures& features, int max_features,
                              const std::vector<double>* applied_offsets_px) {
  std::vector<size_t> order;
  for (size_t i = 0; i < features.size(); ++i) {
    if (features.HasDepth(i)) order.push_back(i);
  }
  const std::vector<cv::KeyPoint>& kps = features.left.keypoints;
  std::stable_sort(order.begin(), order.end(),
                   [&kps](size_t a, size_t b) { return kps[a].response > kps[b].response; });
  if (order.size() > static_cast<size_t>(max_features)) order.resize(max_features);
  std::sort(order.begin(), order.end());  // feature order, as extracted

  LoopKeyframe keyframe;
  keyframe.frame = frame;
  keyframe.features.reserve(order.size());
  for (const size_t i : order) {
    LoopKeyframe::Feature f;
    f.u = kps[i].pt.x;
    f.v = kps[i].pt.y;
    f.u_right = features.u_right[i];
    const double applied = applied_offsets_px ? (*applied_offsets_px)[i] : 0.0;
    f.u_right_measured = static_cast<float>(features.u_right[i] - applied);
    f.x = static_cast<float>(features.points[i].x());
    f.y = static_cast<float>(features.points[i].y());
    f.z = static_cast<float>(features.points[i].z());
    f.octave = static_cast<uint8_t>(std::clamp(kps[i].octave, 0, 255));
    keyframe.features.push_back(f);
    keyframe.descriptors.push_back(features.left.descriptors.row(static_cast<int>(i)));
  }
  return keyframe;
}

std::vector<MapPoint> LoopKeyframe::Points() const {
  std::vector<MapPoint> points(features.size());
  for (size_t i = 0; i < features.size(); ++i) {
    const Feature& f = features[i];
    points[i].id = static_cast<int>(i);
    points[i].p_w = Eigen::Vector3d(f.x, f.y, f.z);
    points[i].descriptor = descriptors.row(static_cast<int>(i));
    points[i].octave = f.octave;
  }
  return points;
}

StereoFeatures LoopKeyframe::Features() const {
  StereoFeatures out;
  out.left.descriptors = descriptors;
  out.left.keypoints.reserve(features.size());
  for (const Feature& f : features) {
    cv::KeyPoint kp(f.u, f.v, 7.0f);
    kp.octave = f.octave;
    out.left.keypoints.push_back(kp);
    out.u_right.push_back(f.u_right);
    out.points.emplace_back(f.x, f.y, f.z);
    out.trusted.push_back(true);
  }
  return out;
}

}  // namespace stereovo
