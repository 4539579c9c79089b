#include "synth/scene.h"

#include <algorithm>
#include <cmath>
#include <deque>
#if defined(__SSE2__)
#include <emmintrin.h>
#endif
#include <limits>
#include <string>

#include "core/util/error.h"
#include "synth/procedural_texture.h"

namespace stereovo {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = 1e-9;

// Walks the cells of a uniform grid crossed by the x-z projection of a ray between t0 and t1.
// visit(ix, iz, t_enter, t_exit) returns false to stop. Cells outside [lo, hi] end the walk.
// inv_dx, inv_dz: 1 / dx, 1 / dz (infinite for a zero component); inv_cell: 1 / cell.
template <class Visit>
void WalkCells(double ox, double oz, double dx, double dz, double inv_dx, double inv_dz, double t0,
               double t1, double gx, double gz, double cell, double inv_cell, int ix_lo, int ix_hi,
               int iz_lo, int iz_hi, Visit&& visit) {
  const double px = ox + dx * t0;
  const double pz = oz + dz * t0;
  int ix = std::clamp(static_cast<int>(FastFloor((px - gx) * inv_cell)), ix_lo, ix_hi);
  int iz = std::clamp(static_cast<int>(FastFloor((pz - gz) * inv_cell)), iz_lo, iz_hi);
  const int sx = dx > 0 ? 1 : -1;
  const int sz = dz > 0 ? 1 : -1;
  const double tdx = dx != 0.0 ? cell * std::abs(inv_dx) : kInf;
  const double tdz = dz != 0.0 ? cell * std::abs(inv_dz) : kInf;
  double tnx = dx > 0 ? (gx + (ix + 1) * cell - ox) * inv_dx
                      : (dx < 0 ? (gx + ix * cell - ox) * inv_dx : kInf);
  double tnz = dz > 0 ? (gz + (iz + 1) * cell - oz) * inv_dz
                      : (dz < 0 ? (gz + iz * cell - oz) * inv_dz : kInf);
  double t = t0;
  while (true) {
    const double te = std::min(std::min(tnx, tnz), t1);
    if (!visit(ix, iz, t, te)) return;
    if (te >= t1) return;
    if (tnx < tnz) {
      ix += sx;
      t = tnx;
      tnx += tdx;
      if (ix < ix_lo || ix > ix_hi) return;
    } else {
      iz += sz;
      t = tnz;
      tnz += tdz;
      if (iz < iz_lo || iz > iz_hi) return;
    }
  }
}

double Dist2ToSegment(const Eigen::Vector2d& p, const Eigen::Vector2d& a,
                      const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double len2 = ab.squaredNorm();
  const double u = len2 > 0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (a + u * ab - p).squaredNorm();
}

// Distance from a segment to an axis-aligned rectangle (0 when they touch).
double SegmentRectDistance(const Eigen::Vector2d& a, const Eigen::Vector2d& b,
                           const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  auto point_rect = [&](const Eigen::Vector2d& p) {
    const double ex = std::max({lo.x() - p.x(), 0.0, p.x() - hi.x()});
    const double ez = std::max({lo.y() - p.y(), 0.0, p.y() - hi.y()});
    return std::sqrt(ex * ex + ez * ez);
  };
  double d = std::min(point_rect(a), point_rect(b));
  const Eigen::Vector2d corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
  for (const auto& c : corners) d = std::min(d, std::sqrt(Dist2ToSegment(c, a, b)));
  return d;
}

}  // namespace

void SceneGridOptions::Validate() const {
  if (!(cell_size > 0.1) || !std::isfinite(cell_size)) {
    ThrowOptionError(&cell_size, "must be > 0.1 m, got " + std::to_string(cell_size));
  }
  if (!(margin >= 0.0) || !std::isfinite(margin)) {
    ThrowOptionError(&margin, "must be >= 0, got " + std::to_string(margin));
  }
  if (!(road_reach >= 0.0) || !std::isfinite(road_reach)) {
    ThrowOptionError(&road_reach, "the road reach must be >= 0, got " + std::to_string(road_reach));
  }
}

ScenePrimitive ScenePrimitive::Box(const Eigen::Vector3d& center, const Eigen::Vector3d& half,
                                   double yaw, Material material, float albedo, uint32_t seed) {
  ScenePrimitive p;
  p.kind = PrimitiveKind::kBox;
  p.center = center;
  p.half = half;
  p.cos_yaw = std::cos(yaw);
  p.sin_yaw = std::sin(yaw);
  p.material = material;
  p.albedo = albedo;
  p.seed = seed;
  return p;
}

ScenePrimitive ScenePrimitive::Cylinder(double x, double z, double y_top, double y_bottom,
                                        double radius, Material material, float albedo,
                                        uint32_t seed) {
  ScenePrimitive p;
  p.kind = PrimitiveKind::kCylinder;
  p.center = {x, 0.5 * (y_top + y_bottom), z};
  p.half = {radius, 0.5 * std::abs(y_bottom - y_top), radius};
  p.material = material;
  p.albedo = albedo;
  p.seed = seed;
  return p;
}

ScenePrimitive ScenePrimitive::Sphere(const Eigen::Vector3d& center, double radius,
                                      Material material, float albedo, uint32_t seed) {
  ScenePrimitive p;
  p.kind = PrimitiveKind::kSphere;
  p.center = center;
  p.half = {radius, radius, radius};
  p.material = material;
  p.albedo = albedo;
  p.seed = seed;
  return p;
}

Eigen::Vector4d ScenePrimitive::FootprintBounds() const {
  double ex = half.x(), ez = half.z();
  if (kind == PrimitiveKind::kBox) {
    ex = std::abs(half.x() * cos_yaw) + std::abs(half.z() * sin_yaw);
    ez = std::abs(half.x() * sin_yaw) + std::abs(half.z() * cos_yaw);
  }
  return {center.x() - ex, center.z() - ez, center.x() + ex, center.z() + ez};
}

double ScenePrimitive::Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                 double t_min) const {
  const double rx = o.x() - center.x();
  const double ry = o.y() - center.y();
  const double rz = o.z() - center.z();
  switch (kind) {
    case PrimitiveKind::kBox: {
      const double lo[3] = {rx * cos_yaw + rz * sin_yaw, ry, -rx * sin_yaw + rz * cos_yaw};
      const double ld[3] = {d.x() * cos_yaw + d.z() * sin_yaw, d.y(),
                            -d.x() * sin_yaw + d.z() * cos_yaw};
      const double h[3] = {half.x(), half.y(), half.z()};
      double tn = -kInf, tf = kInf;
      for (int i : {1, 0, 2}) {  // the vertical slab first: it rejects most rays
        if (std::abs(ld[i]) < 1e-15) {
          if (std::abs(lo[i]) > h[i]) return kInf;
          continue;
        }
        const double inv = 1.0 / ld[i];
        double ta = (-h[i] - lo[i]) * inv;
        double tb = (h[i] - lo[i]) * inv;
        if (ta > tb) std::swap(ta, tb);
        tn = std::max(tn, ta);
        tf = std::min(tf, tb);
        if (tn > tf || tf <= t_min) return kInf;
      }
      return tn > t_min ? tn : kInf;
    }
    case PrimitiveKind::kCylinder: {
      const double r = half.x();
      double best = kInf;
      const double a = d.x() * d.x() + d.z() * d.z();
      if (a > 1e-18) {
        const double b = rx * d.x() + rz * d.z();
        const double c = rx * rx + rz * rz - r * r;
        const double disc = b * b - a * c;
        if (disc >= 0.0) {
          const double t = (-b - std::sqrt(disc)) / a;
          if (t > t_min) {
            const double y = ry + t * d.y();
            if (std::abs(y) <= half.y()) best = t;
          }
        }
      }
      if (std::abs(d.y()) > 1e-15) {  // top cap, y = center - half
        const double t = (-half.y() - ry) / d.y();
        if (t > t_min && t < best) {
          const double x = rx + t * d.x(), z = rz + t * d.z();
          if (x * x + z * z <= r * r) best = t;
        }
      }
      return best;
    }
    case PrimitiveKind::kSphere: {
      const double r = half.x();
      const double a = d.squaredNorm();
      const double b = rx * d.x() + ry * d.y() + rz * d.z();
      const double c = rx * rx + ry * ry + rz * rz - r * r;
      const double disc = b * b - a * c;
      if (disc < 0.0) return kInf;
      const double t = (-b - std::sqrt(disc)) / a;
      return t > t_min ? t : kInf;
    }
  }
  return kInf;
}

SyntheticScene::SyntheticScene(std::vector<ScenePrimitive> primitives,
                               std::vector<RoadSegment> road, const GroundSpec& ground,
                               const std::vector<Eigen::Vector2d>& extra_points,
                               const SceneGridOptions& options)
    : primitives_(std::move(primitives)), road_(std::move(road)), options_(options) {
  options_.Validate();
  for (RoadSegment& s : road_) {
    s.length = (s.b - s.a).norm();
    s.inv_length2 = s.length > 0.0 ? 1.0 / (s.length * s.length) : 0.0;
  }
  ground_enabled_ = ground.enabled;
  default_ground_y_ = ground.default_y;
  cross_sections_ = ground.cross_sections;
  ground_texture_period_ = ground.texture_period;
  if (!(ground_texture_period_ >= 0.0) || !std::isfinite(ground_texture_period_)) {
    ThrowInputError("synthetic world", 0, "the ground's texture period must be >= 0");
  }
  for (const RoadSegment& s : road_) {
    if (!cross_sections_.empty() && s.profile >= cross_sections_.size()) {
      ThrowInputError("synthetic world", 0, "a road segment's profile has no cross-section");
    }
  }
  double min_x = kInf, min_z = kInf, max_x = -kInf, max_z = -kInf;
  auto include = [&](double x, double z) {
    min_x = std::min(min_x, x);
    max_x = std::max(max_x, x);
    min_z = std::min(min_z, z);
    max_z = std::max(max_z, z);
  };
  for (const ScenePrimitive& p : primitives_) {
    const Eigen::Vector4d b = p.FootprintBounds();
    include(b[0], b[1]);
    include(b[2], b[3]);
  }
  for (const RoadSegment& s : road_) {
    include(s.a.x(), s.a.y());
    include(s.b.x(), s.b.y());
  }
  for (const auto& a : ground.anchors) include(a.x(), a.z());
  for (const auto& p : extra_points) include(p.x(), p.y());
  if (!std::isfinite(min_x)) include(0.0, 0.0);
  const double c = options_.cell_size;
  inv_cell_ = 1.0 / c;
  x0_ = std::floor((min_x - options_.margin) / c) * c;
  z0_ = std::floor((min_z - options_.margin) / c) * c;
  nx_ = static_cast<int>(std::ceil((max_x + options_.margin - x0_) / c)) + 1;
  nz_ = static_cast<int>(std::ceil((max_z + options_.margin - z0_) / c)) + 1;
  if (static_cast<double>(nx_) * nz_ > 3.0e7) {
    ThrowInputError("synthetic world", 0,
                    "the world is too large for the grid (" + std::to_string(nx_) + " x " +
                        std::to_string(nz_) + " cells); use a larger synth.cell_size");
  }
  const int cells = nx_ * nz_;
  std::vector<uint32_t> cell_start, cell_items;  // primitives per cell (compressed rows)
  std::vector<float> cell_top, ground_top;       // smallest y of anything / the ground
  auto cell_range = [&](double lo, double hi, double origin, int n, int* a, int* b) {
    *a = std::clamp(static_cast<int>(std::floor((lo - origin) / c)), 0, n - 1);
    *b = std::clamp(static_cast<int>(std::floor((hi - origin) / c)), 0, n - 1);
  };

  // Primitives per cell (compressed rows), by their footprint bounds.
  std::vector<uint32_t> counts(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < primitives_.size(); ++i) {
      const Eigen::Vector4d b = primitives_[i].FootprintBounds();
      int ix0, ix1, iz0, iz1;
      cell_range(b[0], b[2], x0_, nx_, &ix0, &ix1);
      cell_range(b[1], b[3], z0_, nz_, &iz0, &iz1);
      for (int iz = iz0; iz <= iz1; ++iz) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          const int cell = CellIndex(ix, iz);
          if (pass == 0) {
            ++counts[cell + 1];
          } else {
            cell_items[counts[cell]++] = static_cast<uint32_t>(i);
          }
        }
      }
    }
    if (pass == 0) {
      for (int k = 0; k < cells; ++k) counts[k + 1] += counts[k];
      cell_start = counts;
      cell_items.assign(counts[cells], 0);
    }
  }

  // Road segments per cell: those within road_reach of the cell.
  std::vector<uint32_t> road_start, road_items;
  counts.assign(cells + 1, 0);
  const double reach = options_.road_reach;
  for (int pass = 0; pass < 2; ++pass) {
    for (size_t i = 0; i < road_.size(); ++i) {
      const RoadSegment& s = road_[i];
      int ix0, ix1, iz0, iz1;
      cell_range(std::min(s.a.x(), s.b.x()) - reach, std::max(s.a.x(), s.b.x()) + reach, x0_, nx_,
                 &ix0, &ix1);
      cell_range(std::min(s.a.y(), s.b.y()) - reach, std::max(s.a.y(), s.b.y()) + reach, z0_, nz_,
                 &iz0, &iz1);
      for (int iz = iz0; iz <= iz1; ++iz) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          const Eigen::Vector2d lo(x0_ + ix * c, z0_ + iz * c);
          if (SegmentRectDistance(s.a, s.b, lo, lo + Eigen::Vector2d(c, c)) > reach) continue;
          const int cell = CellIndex(ix, iz);
          if (pass == 0) {
            ++counts[cell + 1];
          } else {
            road_items[counts[cell]++] = static_cast<uint32_t>(i);
          }
        }
      }
    }
    if (pass == 0) {
      for (int k = 0; k < cells; ++k) counts[k + 1] += counts[k];
      road_start = counts;
      road_items.assign(counts[cells], 0);
    }
  }
  // What NearestRoad searches: per sub-cell, the cell's segments (in the same order) that can
  // be the nearest to a point of it. A segment farther from the whole sub-cell than another
  // segment is from any of its points (by more than 1e-6 m, far above rounding) is never the
  // nearest nor tied with it there, so the search finds the same segment.
  road_sub_base_.assign(cells, kNoRoad);
  road_sub_start_.assign(1, 0);
  road_sub_items_.clear();
  const double sub = c / kRoadSub;
  for (int cell = 0; cell < cells; ++cell) {
    if (road_start[cell] == road_start[cell + 1]) continue;
    road_sub_base_[cell] = static_cast<uint32_t>(road_sub_start_.size() - 1);
    const int ix = cell % nx_, iz = cell / nx_;
    for (int sz = 0; sz < kRoadSub; ++sz) {
      for (int sx = 0; sx < kRoadSub; ++sx) {
        const Eigen::Vector2d lo(x0_ + ix * c + sx * sub, z0_ + iz * c + sz * sub);
        const Eigen::Vector2d hi = lo + Eigen::Vector2d(sub, sub);
        const Eigen::Vector2d corners[4] = {lo, {hi.x(), lo.y()}, hi, {lo.x(), hi.y()}};
        // Upper bound of the distance from any point of the sub-cell to the nearest segment:
        // the distance to a segment is convex, so its largest value is at a corner.
        double reach_all = kInf;
        for (uint32_t j = road_start[cell]; j < road_start[cell + 1]; ++j) {
          const RoadSegment& s = road_[road_items[j]];
          double far = 0.0;
          for (const Eigen::Vector2d& q : corners) far = std::max(far, Dist2ToSegment(q, s.a, s.b));
          reach_all = std::min(reach_all, std::sqrt(far));
        }
        for (uint32_t j = road_start[cell]; j < road_start[cell + 1]; ++j) {
          const RoadSegment& s = road_[road_items[j]];
          if (SegmentRectDistance(s.a, s.b, lo, hi) <= reach_all + 1e-6) {
            road_sub_items_.push_back(road_items[j]);
          }
        }
        road_sub_start_.push_back(static_cast<uint32_t>(road_sub_items_.size()));
      }
    }
  }

  BuildGround(ground);

  // Tops (smallest y) per cell and per block, for skipping the cells a ray passes above.
  cell_top.assign(cells, std::numeric_limits<float>::infinity());
  ground_top.assign(cells, std::numeric_limits<float>::infinity());
  for (int iz = 0; iz < nz_; ++iz) {
    for (int ix = 0; ix < nx_; ++ix) {
      const int cell = CellIndex(ix, iz);
      double top = kInf;
      if (ground_enabled_) {
        for (int k = 0; k < 4; ++k) {
          top = std::min(top, vertex_y_[(iz + k / 2) * (nx_ + 1) + ix + k % 2]);
        }
        ground_top[cell] = static_cast<float>(top - 1e-3);
      }
      for (uint32_t j = cell_start[cell]; j < cell_start[cell + 1]; ++j) {
        top = std::min(top, primitives_[cell_items[j]].TopY());
      }
      cell_top[cell] = static_cast<float>(top - 1e-3);
    }
  }
  // Squared radius of a vertical cylinder around each primitive (its x-z bounding circle),
  // enlarged by 1e-6 relative plus 1e-9 m so that the ray's reject test in Trace is conservative.
  std::vector<CullInfo> cull(primitives_.size());
  for (size_t i = 0; i < primitives_.size(); ++i) {
    const ScenePrimitive& p = primitives_[i];
    const double r =
        p.kind == PrimitiveKind::kBox ? std::hypot(p.half.x(), p.half.z()) : p.half.x();
    const double rb = r * (1.0 + 1e-6) + 1e-9;
    cull[i] = {p.TopY(), p.center.x(), p.center.z(), rb * rb, static_cast<uint32_t>(i)};
  }
  cell_cull_.resize(cell_items.size());
  for (size_t j = 0; j < cell_items.size(); ++j) cell_cull_[j] = cull[cell_items[j]];
  bnx_ = (nx_ + kBlock - 1) / kBlock;
  bnz_ = (nz_ + kBlock - 1) / kBlock;
  block_top_.assign(bnx_ * bnz_, std::numeric_limits<float>::infinity());
  global_top_ = kInf;
  for (int iz = 0; iz < nz_; ++iz) {
    for (int ix = 0; ix < nx_; ++ix) {
      float& b = block_top_[(iz / kBlock) * bnx_ + ix / kBlock];
      b = std::min(b, cell_top[CellIndex(ix, iz)]);
      global_top_ = std::min(global_top_, static_cast<double>(cell_top[CellIndex(ix, iz)]));
    }
  }
  walk_cells_.resize(cells);
  for (int cell = 0; cell < cells; ++cell) {
    walk_cells_[cell] = {cell_top[cell], ground_top[cell], cell_start[cell], cell_start[cell + 1]};
  }
}

void SyntheticScene::BuildGround(const GroundSpec& ground) {
  const int vx = nx_ + 1, vz = nz_ + 1;
  const double c = options_.cell_size;
  vertex_y_.assign(static_cast<size_t>(vx) * vz, ground.default_y);
  if (!ground_enabled_) return;
  if (!ground.anchors.empty()) {
    // Vertices near the polyline take the height of its nearest point; the rest are filled
    // from the nearest such vertex (breadth first).
    std::vector<double> best(vertex_y_.size(), kInf);
    const int r = 2;
    for (size_t k = 0; k < ground.anchors.size(); ++k) {
      const Eigen::Vector3d& a = ground.anchors[k];
      const Eigen::Vector3d& b = ground.anchors[std::min(k + 1, ground.anchors.size() - 1)];
      const Eigen::Vector2d a2(a.x(), a.z()), ab(b.x() - a.x(), b.z() - a.z());
      const double len2 = ab.squaredNorm();
      const int ix0 = static_cast<int>(std::floor((std::min(a.x(), b.x()) - x0_) / c)) - r;
      const int ix1 = static_cast<int>(std::ceil((std::max(a.x(), b.x()) - x0_) / c)) + r;
      const int iz0 = static_cast<int>(std::floor((std::min(a.z(), b.z()) - z0_) / c)) - r;
      const int iz1 = static_cast<int>(std::ceil((std::max(a.z(), b.z()) - z0_) / c)) + r;
      for (int iz = std::max(0, iz0); iz <= std::min(vz - 1, iz1); ++iz) {
        for (int ix = std::max(0, ix0); ix <= std::min(vx - 1, ix1); ++ix) {
          const Eigen::Vector2d p(x0_ + ix * c, z0_ + iz * c);
          const double u = len2 > 0 ? std::clamp((p - a2).dot(ab) / len2, 0.0, 1.0) : 0.0;
          const double d2 = (a2 + u * ab - p).squaredNorm();
          const size_t i = static_cast<size_t>(iz) * vx + ix;
          if (d2 < best[i]) {
            best[i] = d2;
            vertex_y_[i] = a.y() + u * (b.y() - a.y());
          }
        }
      }
    }
    std::deque<int> queue;
    std::vector<char> done(vertex_y_.size(), 0);
    for (size_t i = 0; i < vertex_y_.size(); ++i) {
      if (best[i] < kInf) {
        done[i] = 1;
        queue.push_back(static_cast<int>(i));
      }
    }
    while (!queue.empty()) {
      const int i = queue.front();
      queue.pop_front();
      const int ix = i % vx, iz = i / vx;
      const int nb[4][2] = {{ix - 1, iz}, {ix + 1, iz}, {ix, iz - 1}, {ix, iz + 1}};
      for (const auto& n : nb) {
        if (n[0] < 0 || n[0] >= vx || n[1] < 0 || n[1] >= vz) continue;
        const int j = n[1] * vx + n[0];
        if (done[j]) continue;
        done[j] = 1;
        vertex_y_[j] = vertex_y_[i];
        queue.push_back(j);
      }
    }
  }
  if (ground.relief) {
    for (int iz = 0; iz < vz; ++iz) {
      for (int ix = 0; ix < vx; ++ix) {
        vertex_y_[static_cast<size_t>(iz) * vx + ix] -= ground.relief(x0_ + ix * c, z0_ + iz * c);
      }
    }
  }
  ground_.resize(static_cast<size_t>(nx_) * nz_);
  for (int iz = 0; iz < nz_; ++iz) {
    for (int ix = 0; ix < nx_; ++ix) {
      const double h00 = vertex_y_[iz * vx + ix], h10 = vertex_y_[iz * vx + ix + 1];
      const double h01 = vertex_y_[(iz + 1) * vx + ix], h11 = vertex_y_[(iz + 1) * vx + ix + 1];
      const double xa = x0_ + ix * c, za = z0_ + iz * c;
      // Local fx = (x - xa) / c, fz = (z - za) / c. Triangle 0 (fx >= fz): h00, h10, h11.
      const double a1 = (h10 - h00) / c, a2 = (h11 - h10) / c;
      const double b1 = (h11 - h01) / c, b2 = (h01 - h00) / c;
      GroundCell& g = ground_[CellIndex(ix, iz)];
      g.c[0][0] = h00 - a1 * xa - a2 * za;
      g.c[0][1] = a1;
      g.c[0][2] = a2;
      g.c[1][0] = h00 - b1 * xa - b2 * za;
      g.c[1][1] = b1;
      g.c[1][2] = b2;
      for (int k = 0; k < 2; ++k)
        g.normal[k] = Eigen::Vector3d(g.c[k][1], -1.0, g.c[k][2]).normalized();
    }
  }
}

double SyntheticScene::GroundY(double x, double z) const {
  if (!ground_enabled_ || ground_.empty()) return default_ground_y_;
  const int ix = static_cast<int>(FastFloor((x - x0_) * inv_cell_));
  const int iz = static_cast<int>(FastFloor((z - z0_) * inv_cell_));
  if (ix < 0 || iz < 0 || ix >= nx_ || iz >= nz_) return default_ground_y_;
  const double fx = (x - x0_) * inv_cell_ - ix, fz = (z - z0_) * inv_cell_ - iz;
  const double* p = ground_[CellIndex(ix, iz)].c[fx >= fz ? 0 : 1];
  return p[0] + p[1] * x + p[2] * z;
}

bool SyntheticScene::NearestRoad(double x, double z, double* lateral, double* arc_length,
                                 int* profile) const {
  const double gx = (x - x0_) * inv_cell_, gz = (z - z0_) * inv_cell_;
  const int ix = static_cast<int>(FastFloor(gx));
  const int iz = static_cast<int>(FastFloor(gz));
  if (ix < 0 || iz < 0 || ix >= nx_ || iz >= nz_ || road_sub_base_.empty()) return false;
  const uint32_t base = road_sub_base_[CellIndex(ix, iz)];
  if (base == kNoRoad) return false;
  const int sx = std::clamp(static_cast<int>((gx - ix) * kRoadSub), 0, kRoadSub - 1);
  const int sz = std::clamp(static_cast<int>((gz - iz) * kRoadSub), 0, kRoadSub - 1);
  const uint32_t range = base + sz * kRoadSub + sx;
  double best = kInf;
  const RoadSegment* nearest = nullptr;
  double nearest_u = 0.0;
  for (uint32_t j = road_sub_start_[range]; j < road_sub_start_[range + 1]; ++j) {
    const RoadSegment& s = road_[road_sub_items_[j]];
    const double abx = s.b.x() - s.a.x(), abz = s.b.y() - s.a.y();
    const double px = x - s.a.x(), pz = z - s.a.y();
    const double u = std::clamp((px * abx + pz * abz) * s.inv_length2, 0.0, 1.0);
    const double ex = px - u * abx, ez = pz - u * abz;
    const double d2 = ex * ex + ez * ez;
    if (d2 < best) {
      best = d2;
      nearest = &s;
      nearest_u = u;
    }
  }
  if (nearest == nullptr) return false;
  const RoadSegment& s = *nearest;
  // Right of travel: (abz, -abx) / len.
  const double side = (x - s.a.x()) * (s.b.y() - s.a.y()) - (z - s.a.y()) * (s.b.x() - s.a.x());
  const double dist = std::sqrt(best);
  *lateral = side >= 0 ? dist : -dist;
  *arc_length = s.s0 + nearest_u * s.length;
  if (profile != nullptr) *profile = s.profile;
  return true;
}

namespace {

// The nearest hit of a ray so far: its parameter and what it hit.
struct NearestHit {
  double t;
  int primitive = SurfaceHit::kNone;
  bool dynamic = false;
};

// The moving primitives against the ray, each after a conservative x-z bounding-circle reject
// like that of the static ones (which the grid holds).
inline void TraceDynamic(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double dxz2,
                         double t_min, const ScenePrimitive* dynamic, int dynamic_count,
                         NearestHit* nearest) {
  for (int i = 0; i < dynamic_count; ++i) {
    const ScenePrimitive& p = dynamic[i];
    const double r2 = p.kind == PrimitiveKind::kBox
                          ? p.half.x() * p.half.x() + p.half.z() * p.half.z()
                          : p.half.x() * p.half.x();
    const double ex = p.center.x() - o.x(), ez = p.center.z() - o.z();
    const double cross = ex * d.z() - ez * d.x();
    if (cross * cross > r2 * (1.0 + 4e-6) * dxz2 + 1e-12) continue;
    const double t = p.Intersect(o, d, t_min);
    if (t < nearest->t) *nearest = {t, i, true};
  }
}

// Clips the ray's [*t0, *t1] to the x-z rectangle [lo, hi] (x, z pairs; inv: 1 / direction, inf
// for 0). False when nothing of the ray is left.
inline bool ClipToRectangle(const double o[2], const double d[2], const double inv[2],
                            const double lo[2], const double hi[2], double* t0, double* t1) {
  for (int k = 0; k < 2 && *t0 <= *t1; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (o[k] < lo[k] || o[k] > hi[k]) *t1 = -1.0;
      continue;
    }
    double ta = (lo[k] - o[k]) * inv[k], tb = (hi[k] - o[k]) * inv[k];
    if (ta > tb) std::swap(ta, tb);
    *t0 = std::max(*t0, ta);
    *t1 = std::min(*t1, tb);
  }
  return *t0 <= *t1;
}

// The primitives tested last along a ray, so that one spanning several cells is tested once.
class Mailbox {
 public:
  Mailbox() { std::fill(slots_, slots_ + kSize, 0xffffffffU); }
  bool Seen(uint32_t index) const {
#if defined(__SSE2__)
    const __m128i key = _mm_set1_epi32(static_cast<int>(index));
    const __m128i hit_lo =
        _mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(slots_)), key);
    const __m128i hit_hi =
        _mm_cmpeq_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(slots_ + 4)), key);
    return _mm_movemask_epi8(_mm_or_si128(hit_lo, hit_hi)) != 0;
#else
    bool seen = false;
    for (int k = 0; k < kSize; ++k) seen |= slots_[k] == index;
    return seen;
#endif
  }
  void Add(uint32_t index) {
    slots_[next_] = index;
    next_ = (next_ + 1) & (kSize - 1);
  }

 private:
  static constexpr int kSize = 8;  // a power of two; two SSE registers
  alignas(16) uint32_t slots_[kSize];
  int next_ = 0;
};

}  // namespace

bool SyntheticScene::Trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min,
                           double t_max, const ScenePrimitive* dynamic, int dynamic_count,
                           SurfaceHit* hit) const {
  NearestHit nearest{t_max};
  double& best = nearest.t;
  const double dxz2 = d.x() * d.x() + d.z() * d.z();
  TraceDynamic(o, d, dxz2, t_min, dynamic, dynamic_count, &nearest);
  // Clip the ray to the grid's x-z rectangle.
  const double c = options_.cell_size;
  double t0 = t_min, t1 = best;
  const double lo[2] = {x0_, z0_}, hi[2] = {x0_ + nx_ * c, z0_ + nz_ * c};
  const double inv_dx = d.x() != 0.0 ? 1.0 / d.x() : kInf;
  const double inv_dz = d.z() != 0.0 ? 1.0 / d.z() : kInf;
  const double oo[2] = {o.x(), o.z()}, dd[2] = {d.x(), d.z()}, inv[2] = {inv_dx, inv_dz};
  if (ClipToRectangle(oo, dd, inv, lo, hi, &t0, &t1)) {
    const double oy = o.y(), dy = d.y();
    bool stop = false;
    Mailbox mailbox;
    auto visit_cell = [&](int ix, int iz, double ta, double tb) {
      if (ta > best) {
        stop = true;
        return false;
      }
      const double ya = oy + dy * ta, yb = oy + dy * std::min(tb, best);
      const WalkCell& wc = walk_cells_[CellIndex(ix, iz)];
      if (std::max(ya, yb) < wc.top) return true;  // passes above everything here
      if (ground_enabled_ && std::max(ya, yb) >= wc.ground_top &&
          GroundCellHit(ix, iz, o, d, t_min, ta, tb, &best)) {
        nearest.primitive = SurfaceHit::kGround;
        nearest.dynamic = false;
      }
      const double ray_low = std::max(ya, yb);  // lowest point of the ray in this cell
      for (uint32_t j = wc.items_begin; j < wc.items_end; ++j) {
        const CullInfo& cull = cell_cull_[j];
        // A hit inside this cell lies below the primitive's top; a hit elsewhere is found in the
        // cell where it lies.
        if (ray_low < cull.top_y) continue;
        // Conservative reject: the x-z line of the ray passes outside the primitive's bounding
        // circle (radius with a relative margin far above rounding, so no hit is lost).
        const double ex = cull.cx - o.x(), ez = cull.cz - o.z();
        const double cross = ex * d.z() - ez * d.x();
        if (cross * cross > cull.r2 * dxz2) continue;
        if (mailbox.Seen(cull.index)) continue;
        mailbox.Add(cull.index);
        const double t = primitives_[cull.index].Intersect(o, d, t_min);
        if (t < best) nearest = {t, static_cast<int>(cull.index), false};
      }
      return true;
    };
    auto visit_block = [&](int bx, int bz, double ta, double tb) {
      if (ta > best) return false;
      const double ya = oy + dy * ta, yb = oy + dy * std::min(tb, best);
      if (dy <= 0.0 && ya < global_top_) return false;  // rising above everything
      if (std::max(ya, yb) < block_top_[bz * bnx_ + bx]) return true;
      const int ix0 = bx * kBlock, iz0 = bz * kBlock;
      WalkCells(o.x(), o.z(), d.x(), d.z(), inv_dx, inv_dz, ta, tb, x0_, z0_, c, inv_cell_, ix0,
                std::min(ix0 + kBlock, nx_) - 1, iz0, std::min(iz0 + kBlock, nz_) - 1, visit_cell);
      return !stop;
    };
    WalkCells(o.x(), o.z(), d.x(), d.z(), inv_dx, inv_dz, t0, t1, x0_, z0_, c * kBlock,
              inv_cell_ / kBlock, 0, bnx_ - 1, 0, bnz_ - 1, visit_block);
  }
  if (nearest.primitive == SurfaceHit::kNone) return false;
  hit->t = best;
  hit->primitive = nearest.primitive;
  hit->dynamic = nearest.dynamic;
  if (nearest.primitive == SurfaceHit::kGround) {
    FillGroundHit(o, d, hit);
  } else {
    FillHit(nearest.dynamic ? dynamic[nearest.primitive] : primitives_[nearest.primitive], o, d,
            hit);
  }
  return true;
}

void SyntheticScene::FillGroundHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                                   SurfaceHit* hit) const {
  hit->point = o + hit->t * d;
  const int ix =
      std::clamp(static_cast<int>(FastFloor((hit->point.x() - x0_) * inv_cell_)), 0, nx_ - 1);
  const int iz =
      std::clamp(static_cast<int>(FastFloor((hit->point.z() - z0_) * inv_cell_)), 0, nz_ - 1);
  const double fx = (hit->point.x() - x0_) * inv_cell_ - ix;
  const double fz = (hit->point.z() - z0_) * inv_cell_ - iz;
  hit->normal = ground_[CellIndex(ix, iz)].normal[fx >= fz ? 0 : 1];
  if (hit->normal.dot(d) > 0) hit->normal = -hit->normal;
  hit->uv = {hit->point.x(), hit->point.z()};
  hit->face = 2;
}

void SyntheticScene::FillHit(const ScenePrimitive& p, const Eigen::Vector3d& o,
                             const Eigen::Vector3d& d, SurfaceHit* hit) const {
  hit->point = o + hit->t * d;
  const Eigen::Vector3d r = hit->point - p.center;
  const double base_height = p.half.y() - r.y();  // metres above the bottom
  switch (p.kind) {
    case PrimitiveKind::kBox: {
      const double l[3] = {r.x() * p.cos_yaw + r.z() * p.sin_yaw, r.y(),
                           -r.x() * p.sin_yaw + r.z() * p.cos_yaw};
      const double h[3] = {p.half.x(), p.half.y(), p.half.z()};
      int axis = 0;
      double best = -1.0;
      for (int i = 0; i < 3; ++i) {
        const double q = std::abs(l[i]) - h[i];  // closest to 0 on the face hit
        if (best < 0 || std::abs(q) < best) {
          best = std::abs(q);
          axis = i;
        }
      }
      const double sign = l[axis] >= 0 ? 1.0 : -1.0;
      hit->face = 2 * axis + (sign > 0 ? 0 : 1);
      if (axis == 0) {
        hit->normal = sign * Eigen::Vector3d(p.cos_yaw, 0, p.sin_yaw);
        hit->uv = {l[2] + (sign > 0 ? 0.0 : 311.0), base_height};
      } else if (axis == 2) {
        hit->normal = sign * Eigen::Vector3d(-p.sin_yaw, 0, p.cos_yaw);
        hit->uv = {l[0] + (sign > 0 ? 0.0 : 577.0), base_height};
      } else {
        hit->normal = Eigen::Vector3d(0, sign, 0);
        hit->uv = {l[0], l[2]};
      }
      break;
    }
    case PrimitiveKind::kCylinder: {
      if (std::abs(r.y() + p.half.y()) < 1e-6 &&
          r.x() * r.x() + r.z() * r.z() < p.half.x() * p.half.x() * 0.999) {
        hit->normal = {0, -1, 0};
        hit->face = 2;
        hit->uv = {r.x(), r.z()};
      } else {
        hit->normal = Eigen::Vector3d(r.x(), 0, r.z()).normalized();
        hit->face = 0;
        hit->uv = {std::atan2(r.z(), r.x()) * p.half.x(), base_height};
      }
      break;
    }
    case PrimitiveKind::kSphere: {
      hit->normal = r.normalized();
      hit->face = 0;
      hit->uv = {std::atan2(r.z(), r.x()) * p.half.x(), base_height};
      break;
    }
  }
  if (hit->normal.dot(d) > 0) hit->normal = -hit->normal;
}

}  // namespace stereovo
