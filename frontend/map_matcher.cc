#include "frontend/map_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <opencv2/features2d.hpp>

namespace stereovo {

namespace {

// Uniform grid over the image holding feature indices, for radius queries.
class KeypointGrid {
 public:
  KeypointGrid(const std::vector<cv::KeyPoint>& kps, int width, int height, int cell)
      : cell_(cell), cols_(width / cell + 1), rows_(height / cell + 1), cells_(cols_ * rows_) {
    for (int i = 0; i < static_cast<int>(kps.size()); ++i) {
      const int cx = std::clamp(static_cast<int>(kps[i].pt.x) / cell_, 0, cols_ - 1);
      const int cy = std::clamp(static_cast<int>(kps[i].pt.y) / cell_, 0, rows_ - 1);
      cells_[cy * cols_ + cx].push_back(i);
    }
  }
  template <typename F>
  void ForEachNear(double u, double v, double r, F&& f) const {
    const int x0 = std::max(0, static_cast<int>(std::floor((u - r) / cell_)));
    const int x1 = std::min(cols_ - 1, static_cast<int>(std::floor((u + r) / cell_)));
    const int y0 = std::max(0, static_cast<int>(std::floor((v - r) / cell_)));
    const int y1 = std::min(rows_ - 1, static_cast<int>(std::floor((v + r) / cell_)));
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (int i : cells_[y * cols_ + x]) f(i);
  }

 private:
  int cell_, cols_, rows_;
  std::vector<std::vector<int>> cells_;
};

double MaxDistance(const cv::Mat& descriptors, const MatcherOptions& o) {
  return descriptors.type() == CV_8U ? o.max_hamming : o.max_l2;
}

// One-to-one: when two map points claim the same feature the closer descriptor wins.
std::vector<Match> ResolveConflicts(const std::vector<Match>& matches,
                                    const std::vector<double>& distances, size_t num_features) {
  std::vector<int> owner(num_features, -1);
  for (size_t k = 0; k < matches.size(); ++k) {
    int& o = owner[matches[k].second];
    if (o < 0 || distances[k] < distances[o] || (distances[k] == distances[o] && k < size_t(o))) {
      o = static_cast<int>(k);
    }
  }
  std::vector<Match> out;
  for (size_t k = 0; k < matches.size(); ++k) {
    if (owner[matches[k].second] == static_cast<int>(k)) out.push_back(matches[k]);
  }
  return out;
}

}  // namespace

std::vector<Match> MatchByProjection(const StereoCamera& camera, const std::vector<MapPoint>& map,
                                     const Pose& T_c_w, const StereoFeatures& current,
                                     double radius_px, const MatcherOptions& options) {
  std::vector<Match> matches;
  std::vector<double> distances;
  if (map.empty() || current.size() == 0) return matches;
  const auto& kps = current.left.keypoints;
  const KeypointGrid grid(kps, camera.width, camera.height, 32);
  const double max_dist = MaxDistance(current.left.descriptors, options);
  for (int m = 0; m < static_cast<int>(map.size()); ++m) {
    const Eigen::Vector3d p = T_c_w * map[m].p_w;
    if (p.z() < 0.1) continue;
    const Eigen::Vector2d uv = camera.Project(p);
    if (!camera.InImage(uv.x(), uv.y())) continue;
    const double r = radius_px * std::pow(1.2, map[m].octave);
    double best = std::numeric_limits<double>::max();
    double second = best;
    int best_i = -1;
    grid.ForEachNear(uv.x(), uv.y(), r, [&](int i) {
      if (std::abs(kps[i].octave - map[m].octave) > 1) return;
      const double du = kps[i].pt.x - uv.x();
      const double dv = kps[i].pt.y - uv.y();
      if (du * du + dv * dv > r * r) return;
      const double d = DescriptorDistance(map[m].descriptor, 0, current.left.descriptors, i);
      if (d < best) {
        second = best;
        best = d;
        best_i = i;
      } else if (d < second) {
        second = d;
      }
    });
    if (best_i < 0 || best > max_dist) continue;
    if (second < std::numeric_limits<double>::max() && best > options.ratio * second) continue;
    matches.emplace_back(m, best_i);
    distances.push_back(best);
  }
  return ResolveConflicts(matches, distances, kps.size());
}

std::vector<Match> MatchByDescriptor(const std::vector<MapPoint>& map,
                                     const StereoFeatures& current, const MatcherOptions& options) {
  std::vector<Match> matches;
  if (map.empty() || current.size() < 2) return matches;
  cv::Mat map_desc;
  for (const MapPoint& mp : map) map_desc.push_back(mp.descriptor);
  const bool binary = map_desc.type() == CV_8U;
  cv::BFMatcher matcher(binary ? cv::NORM_HAMMING : cv::NORM_L2);
  std::vector<std::vector<cv::DMatch>> knn;
  matcher.knnMatch(map_desc, current.left.descriptors, knn, 2);
  std::vector<int> reverse_best;
  if (options.cross_check) {
    std::vector<cv::DMatch> back;
    matcher.match(current.left.descriptors, map_desc, back);
    reverse_best.assign(current.size(), -1);
    for (const cv::DMatch& d : back) reverse_best[d.queryIdx] = d.trainIdx;
  }
  const double max_dist = MaxDistance(map_desc, options);
  std::vector<double> distances;
  for (const auto& k : knn) {
    if (k.empty() || k[0].distance > max_dist) continue;
    if (k.size() > 1 && k[0].distance > options.ratio * k[1].distance) continue;
    if (options.cross_check && reverse_best[k[0].trainIdx] != k[0].queryIdx) continue;
    matches.emplace_back(k[0].queryIdx, k[0].trainIdx);
    distances.push_back(k[0].distance);
  }
  return ResolveConflicts(matches, distances, current.size());
}

}  // namespace stereovo
