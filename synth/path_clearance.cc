#include "synth/path_clearance.h"

#include <algorithm>
#include <cmath>

namespace stereovo {

namespace {

double PointRectDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& h) {
  const double ex = std::max(std::abs(p.x()) - h.x(), 0.0);
  const double ez = std::max(std::abs(p.y()) - h.y(), 0.0);
  return std::sqrt(ex * ex + ez * ez);
}

double PointSegmentDistance(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                            const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).norm();
}

// Distance in x-z from the footprint of `p` to the segment a-b.
double FootprintSegmentDistance(const ScenePrimitive& p, const Eigen::Vector2d& a,
                                const Eigen::Vector2d& b) {
  const Eigen::Vector2d c(p.center.x(), p.center.z());
  if (p.kind != PrimitiveKind::kBox) return PointSegmentDistance(c, a, b) - p.half.x();
  // Into the box frame (u, w), then segment-to-rectangle distance.
  auto local = [&](const Eigen::Vector2d& q) {
    const Eigen::Vector2d r = q - c;
    return Eigen::Vector2d(r.x() * p.cos_yaw + r.y() * p.sin_yaw,
                           -r.x() * p.sin_yaw + r.y() * p.cos_yaw);
  };
  const Eigen::Vector2d la = local(a), lb = local(b), h(p.half.x(), p.half.z());
  double d = std::min(PointRectDistance(la, h), PointRectDistance(lb, h));
  const Eigen::Vector2d corners[4] = {
      {-h.x(), -h.y()}, {h.x(), -h.y()}, {h.x(), h.y()}, {-h.x(), h.y()}};
  for (const auto& q : corners) d = std::min(d, PointSegmentDistance(q, la, lb));
  // A segment crossing the rectangle with both ends outside: its ends are then within one
  // segment length, which is far below any clearance in use; treat it as touching.
  if ((la - lb).norm() > d && PointRectDistance(0.5 * (la + lb), h) == 0.0) d = 0.0;
  return d;
}

}  // namespace

PathClearance::PathClearance(const RoadPath& path) {
  const auto& pts = path.points();
  double min_x = 1e300, min_z = 1e300, max_x = -1e300, max_z = -1e300;
  for (const auto& p : pts) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_z = std::min(min_z, p.z());
    max_z = std::max(max_z, p.z());
  }
  x0_ = min_x - kCell;
  z0_ = min_z - kCell;
  nx_ = static_cast<int>((max_x - x0_) / kCell) + 2;
  nz_ = static_cast<int>((max_z - z0_) / kCell) + 2;
  cells_.resize(static_cast<size_t>(nx_) * nz_);
  for (size_t i = 0; i + 1 < pts.size(); ++i) {
    const Eigen::Vector2d a(pts[i].x(), pts[i].z()), b(pts[i + 1].x(), pts[i + 1].z());
    segments_.push_back({a, b});
    const int ix0 = Ix(std::min(a.x(), b.x())), ix1 = Ix(std::max(a.x(), b.x()));
    const int iz0 = Iz(std::min(a.y(), b.y())), iz1 = Iz(std::max(a.y(), b.y()));
    for (int iz = iz0; iz <= iz1; ++iz) {
      for (int ix = ix0; ix <= ix1; ++ix) cells_[iz * nx_ + ix].push_back(segments_.size() - 1);
    }
  }
}

bool PathClearance::Clear(const ScenePrimitive& p, double clearance) const {
  const Eigen::Vector4d b = p.FootprintBounds();
  const double r = clearance + kCell;
  const int ix0 = Ix(b[0] - r), ix1 = Ix(b[2] + r), iz0 = Iz(b[1] - r), iz1 = Iz(b[3] + r);
  for (int iz = iz0; iz <= iz1; ++iz) {
    for (int ix = ix0; ix <= ix1; ++ix) {
      for (size_t k : cells_[iz * nx_ + ix]) {
        if (FootprintSegmentDistance(p, segments_[k].first, segments_[k].second) < clearance) {
          return false;
        }
      }
    }
  }
  return true;
}

double PathClearance::DistanceTo(const Eigen::Vector2d& p, double max_distance) const {
  // Rings of cells around p's cell, outwards: a segment listed in ring r + 1 lies at least
  // r cells away, so the search stops when the nearest so far is closer than that.
  const int ix = Ix(p.x()), iz = Iz(p.y());
  const int rings = static_cast<int>(std::ceil(max_distance / kCell)) + 1;
  double best = max_distance;
  for (int r = 0; r <= rings && best > (r - 1) * kCell; ++r) {
    for (int jz = iz - r; jz <= iz + r; ++jz) {
      if (jz < 0 || jz >= nz_) continue;
      const bool edge_row = jz == iz - r || jz == iz + r;
      for (int jx = ix - r; jx <= ix + r; jx += (edge_row || r == 0) ? 1 : 2 * r) {
        if (jx < 0 || jx >= nx_) continue;
        for (size_t k : cells_[jz * nx_ + jx]) {
          best = std::min(best, PointSegmentDistance(p, segments_[k].first, segments_[k].second));
        }
      }
    }
  }
  return best;
}

int PathClearance::Ix(double x) const {
  return std::clamp(static_cast<int>(std::floor((x - x0_) / kCell)), 0, nx_ - 1);
}

int PathClearance::Iz(double z) const {
  return std::clamp(static_cast<int>(std::floor((z - z0_) / kCell)), 0, nz_ - 1);
}

}  // namespace stereovo
