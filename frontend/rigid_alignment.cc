#include "frontend/rigid_alignment.h"

#include <random>

#include <Eigen/SVD>

namespace stereovo {

bool AlignPoints(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                 const std::vector<double>& weights, Pose* T_b_a) {
  const size_t n = a.size();
  if (n < 3 || b.size() != n || weights.size() != n) return false;
  double wsum = 0.0;
  Eigen::Vector3d ca = Eigen::Vector3d::Zero();
  Eigen::Vector3d cb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < n; ++i) {
    wsum += weights[i];
    ca += weights[i] * a[i];
    cb += weights[i] * b[i];
  }
  if (!(wsum > 0.0)) return false;
  ca /= wsum;
  cb /= wsum;
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < n; ++i) S += weights[i] * (b[i] - cb) * (a[i] - ca).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  if (svd.singularValues()(1) < 1e-12 * std::max(1.0, svd.singularValues()(0))) return false;
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixU() * svd.matrixV().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Pose T = Pose::Identity();
  T.linear() = svd.matrixU() * D * svd.matrixV().transpose();
  T.translation() = cb - T.linear() * ca;
  if (!T.matrix().allFinite()) return false;
  *T_b_a = T;
  return true;
}

bool AlignPointsRansac(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b,
                       const AlignmentRansacOptions& options, uint64_t seed, Pose* T_b_a,
                       std::vector<bool>* inliers) {
  const int n = static_cast<int>(a.size());
  if (n < 3) return false;
  auto is_inlier = [&](const Pose& T, int i) {
    const double z = std::max(a[i].z(), b[i].z());
    const double tol = options.inlier_threshold_m + options.depth_tolerance_per_m2 * z * z;
    return (T * a[i] - b[i]).squaredNorm() <= tol * tol;
  };
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> pick(0, n - 1);
  int best_count = -1;
  Pose best = Pose::Identity();
  const std::vector<double> unit(3, 1.0);
  for (int it = 0; it < options.max_iterations; ++it) {
    const int i0 = pick(rng);
    int i1 = pick(rng);
    int i2 = pick(rng);
    if (i1 == i0 || i2 == i0 || i2 == i1) continue;
    Pose T;
    if (!AlignPoints({a[i0], a[i1], a[i2]}, {b[i0], b[i1], b[i2]}, unit, &T)) continue;
    int count = 0;
    for (int i = 0; i < n; ++i) count += is_inlier(T, i);
    if (count > best_count) {
      best_count = count;
      best = T;
    }
  }
  if (best_count < options.min_inliers) return false;
  std::vector<Eigen::Vector3d> ia, ib;
  std::vector<double> w;
  inliers->assign(n, false);
  for (int i = 0; i < n; ++i) {
    if (!is_inlier(best, i)) continue;
    (*inliers)[i] = true;
    ia.push_back(a[i]);
    ib.push_back(b[i]);
    const double z = std::max(1.0, std::max(a[i].z(), b[i].z()));
    w.push_back(1.0 / (z * z * z * z));
  }
  return AlignPoints(ia, ib, w, T_b_a);
}

}  // namespace stereovo
