#include "frontend/pnp_ransac.h"

#include <algorithm>
#include <cmath>
#include <random>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace stereovo {

namespace {

// Inliers of T. With `must_beat` >= 0 the count stops, returning -1, as soon as it can no longer
// exceed `must_beat`: the hypothesis would be rejected anyway.
int CountInliers(const StereoCamera& cam, const std::vector<Eigen::Vector3d>& p_w,
                 const std::vector<Eigen::Vector2d>& uv, const std::vector<double>& sigma,
                 double threshold, const Pose& T, std::vector<bool>* inliers, int must_beat = -1) {
  int count = 0;
  const double t2 = threshold * threshold;
  if (inliers) inliers->assign(p_w.size(), false);
  const int n = static_cast<int>(p_w.size());
  // Misses allowed before even all remaining points could not lift the count above must_beat.
  int misses_left = must_beat >= 0 ? n - must_beat - 1 : n;
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d p = T * p_w[i];
    bool in = false;
    if (p.z() > 1e-3) {
      const Eigen::Vector2d e = cam.Project(p) - uv[i];
      in = e.squaredNorm() <= t2 * sigma[i] * sigma[i];
    }
    if (in) {
      ++count;
      if (inliers) (*inliers)[i] = true;
    } else if (--misses_left < 0) {
      return -1;
    }
  }
  return count;
}

}  // namespace

PnpResult SolvePnpRansac(const StereoCamera& camera, const std::vector<Eigen::Vector3d>& p_w,
                         const std::vector<Eigen::Vector2d>& uv, const std::vector<double>& sigma,
                         const PnpRansacOptions& options, uint64_t seed, const Pose* prior) {
  PnpResult result;
  const int n = static_cast<int>(p_w.size());
  if (n < 4) return result;
  const cv::Matx33d K(camera.fx, 0, camera.cx, 0, camera.fy, camera.cy, 0, 0, 1);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int best_count = -1;
  Pose best = Pose::Identity();
  if (prior) {
    best_count =
        CountInliers(camera, p_w, uv, sigma, options.reprojection_threshold_px, *prior, nullptr);
    best = *prior;
  }
  int needed = options.max_iterations;
  int it = 0;
  std::vector<cv::Point3d> obj(3);
  std::vector<cv::Point2d> img(3);
  for (; it < needed && it < options.max_iterations; ++it) {
    int idx[3];
    idx[0] = pick(rng);
    do idx[1] = pick(rng);
    while (idx[1] == idx[0]);
    do idx[2] = pick(rng);
    while (idx[2] == idx[0] || idx[2] == idx[1]);
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d& P = p_w[idx[k]];
      obj[k] = cv::Point3d(P.x(), P.y(), P.z());
      img[k] = cv::Point2d(uv[idx[k]].x(), uv[idx[k]].y());
    }
    std::vector<cv::Mat> rvecs, tvecs;
    int solutions = 0;
    try {
      solutions = cv::solveP3P(obj, img, K, cv::noArray(), rvecs, tvecs, cv::SOLVEPNP_P3P);
    } catch (const cv::Exception&) {
      continue;  // degenerate sample (collinear points)
    }
    for (int s = 0; s < solutions; ++s) {
      cv::Matx33d Rcv;
      cv::Rodrigues(rvecs[s], Rcv);
      Eigen::Matrix3d R;
      cv::cv2eigen(cv::Mat(Rcv), R);
      Pose T = Pose::Identity();
      T.linear() = R;
      T.translation() =
          Eigen::Vector3d(tvecs[s].at<double>(0), tvecs[s].at<double>(1), tvecs[s].at<double>(2));
      if (!T.matrix().allFinite()) continue;
      const int count = CountInliers(camera, p_w, uv, sigma, options.reprojection_threshold_px, T,
                                     nullptr, std::max(best_count, 0));
      if (count > best_count) {
        best_count = count;
        best = T;
        // Adaptive stopping: iterations for `confidence` at the current inlier ratio.
        const double ratio = static_cast<double>(count) / n;
        const double denom = std::log(std::max(1e-12, 1.0 - ratio * ratio * ratio));
        if (denom < 0.0) {
          needed = static_cast<int>(std::ceil(std::log(1.0 - options.confidence) / denom));
        }
      }
    }
  }
  result.iterations = it;
  if (best_count < options.min_inliers) return result;
  result.T_c_w = best;
  result.num_inliers = CountInliers(camera, p_w, uv, sigma, options.reprojection_threshold_px, best,
                                    &result.inliers);
  result.ok = true;
  return result;
}

}  // namespace stereovo
