#include "synth/view_bins.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "synth/procedural_texture.h"

namespace stereovo {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Pixels added around every projected bound: far more than the rounding of a pixel's ray.
constexpr double kPixelMargin = 1.0;
// Metres added around every bounding box: far more than the rounding of the hit tests and the
// 1e-6 (in t) the ground test accepts beyond a cell.
constexpr double kBoxMargin = 1e-3;

struct ScreenBounds {
  double key;  // least depth
  double u0, v0, u1, v1;
};

// Projection of the view; culls and bounds convex solids given by their corners.
class ViewProjector {
 public:
  ViewProjector(const StereoCamera& camera, const Pose& T_w_cam, double z_near)
      : Rt_(T_w_cam.linear().transpose()),
        o_(T_w_cam.translation()),
        fx_(camera.fx),
        fy_(camera.fy),
        cx_(camera.cx),
        cy_(camera.cy),
        z_near_(z_near) {
    // Image edges as slopes x / z and y / z, a few pixels outside the image.
    const double m = kPixelMargin + 2.0;
    const double a[4] = {(-m - cx_) / fx_, (camera.width - 1 + m - cx_) / fx_, (-m - cy_) / fy_,
                         (camera.height - 1 + m - cy_) / fy_};
    for (int k = 0; k < 4; ++k) {
      slope_[k] = a[k];
      inv_norm_[k] = 1.0 / std::sqrt(1.0 + a[k] * a[k]);
    }
  }

  Eigen::Vector3d ToCamera(const Eigen::Vector3d& p) const { return Rt_ * (p - o_); }

  // False when the sphere lies wholly behind the near plane or outside the image's frustum.
  bool MaybeVisible(const Eigen::Vector3d& center, double radius) const {
    const Eigen::Vector3d c = ToCamera(center);
    const double r = radius * (1.0 + 1e-6) + kBoxMargin;
    if (c.z() + r < z_near_) return false;
    if ((c.x() - slope_[0] * c.z()) * inv_norm_[0] < -r) return false;
    if ((slope_[1] * c.z() - c.x()) * inv_norm_[1] < -r) return false;
    if ((c.y() - slope_[2] * c.z()) * inv_norm_[2] < -r) return false;
    if ((slope_[3] * c.z() - c.y()) * inv_norm_[3] < -r) return false;
    return true;
  }

  // Bounds of the part at depth >= z_near of the convex hull of the eight corners of a box
  // (corner k: bit j set for the + side of its axis j). False when no part is in front.
  bool ProjectBox(const Eigen::Vector3d (&world)[8], ScreenBounds* b) const {
    Eigen::Vector3d c[8];
    int front = 0;
    for (int k = 0; k < 8; ++k) {
      c[k] = ToCamera(world[k]);
      if (c[k].z() >= z_near_) front |= 1 << k;
    }
    if (front == 0) return false;
    b->key = kInf;
    b->u0 = b->v0 = kInf;
    b->u1 = b->v1 = -kInf;
    auto add = [&](const Eigen::Vector3d& p, double z) {
      const double u = cx_ + fx_ * p.x() / z, v = cy_ + fy_ * p.y() / z;
      b->u0 = std::min(b->u0, u);
      b->u1 = std::max(b->u1, u);
      b->v0 = std::min(b->v0, v);
      b->v1 = std::max(b->v1, v);
      b->key = std::min(b->key, z);
    };
    for (int k = 0; k < 8; ++k) {
      if (front & (1 << k)) add(c[k], c[k].z());
    }
    if (front != 0xff) {
      // Where the edges cross the near plane.
      for (int k = 0; k < 8; ++k) {
        for (int bit = 1; bit < 8; bit <<= 1) {
          const int j = k | bit;
          if (j == k || ((front >> k) & 1) == ((front >> j) & 1)) continue;
          const double s = (z_near_ - c[k].z()) / (c[j].z() - c[k].z());
          add(c[k] + s * (c[j] - c[k]), z_near_);
        }
      }
    }
    return true;
  }

 private:
  Eigen::Matrix3d Rt_;
  Eigen::Vector3d o_;
  double fx_, fy_, cx_, cy_, z_near_;
  double slope_[4], inv_norm_[4];
};

// Corners of an axis-aligned box.
void AxisBoxCorners(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi,
                    Eigen::Vector3d (&corners)[8]) {
  for (int k = 0; k < 8; ++k) {
    corners[k] = Eigen::Vector3d((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                                 (k & 4) ? hi.z() : lo.z());
  }
}

// Corners of a primitive's bounding box (the box itself for boxes) and its bounding sphere.
void PrimitiveBounds(const ScenePrimitive& p, Eigen::Vector3d (&corners)[8], double* radius) {
  const Eigen::Vector3d h = p.half * (1.0 + 1e-6) + Eigen::Vector3d::Constant(kBoxMargin);
  *radius = h.norm();
  if (p.kind == PrimitiveKind::kBox) {
    const Eigen::Vector3d u(p.cos_yaw, 0.0, p.sin_yaw), w(-p.sin_yaw, 0.0, p.cos_yaw);
    for (int k = 0; k < 8; ++k) {
      corners[k] = p.center + ((k & 1) ? h.x() : -h.x()) * u +
                   Eigen::Vector3d(0.0, (k & 2) ? h.y() : -h.y(), 0.0) +
                   ((k & 4) ? h.z() : -h.z()) * w;
    }
  } else {
    AxisBoxCorners(p.center - h, p.center + h, corners);
  }
}

// The nearest hit of a ray so far: its parameter and what it hit.
struct NearestHit {
  double t;
  int primitive = SurfaceHit::kNone;
  bool dynamic = false;
};

// A ground cell's hit and where the ray enters the cell.
struct GroundHit {
  double ta, t;
};

// The walk meets the cells in the order of ta and takes a cell's hit when it is nearer than
// anything before; it stops at a cell beyond the nearest hit. (A ground hit may lie up to 1e-6
// outside its cell, so near a cell side two cells can offer slightly different t.)
void TakeGroundHits(GroundHit* ground, int ground_hits, NearestHit* nearest) {
  std::sort(ground, ground + ground_hits,
            [](const GroundHit& a, const GroundHit& b) { return a.ta < b.ta; });
  // An exact tie with a static primitive (a face meeting the ground) goes to the ground, which
  // the walk tests first in the cell of the hit.
  for (int k = 0; k < ground_hits && ground[k].ta <= nearest->t; ++k) {
    if (ground[k].t < nearest->t ||
        (ground[k].t == nearest->t && nearest->primitive >= 0 && !nearest->dynamic)) {
      *nearest = {ground[k].t, SurfaceHit::kGround, false};
    }
  }
}

}  // namespace

template <typename View, typename Add>
void SceneViewBins::AddGroundCells(const View& view, Add&& add) {
  const SyntheticScene& scene = *scene_;
  const double c = scene.options_.cell_size;
  const int vx = scene.nx_ + 1;
  const int block = SyntheticScene::kBlock;
  Eigen::Vector3d corners[8];
  for (int bz = 0; bz < scene.bnz_; ++bz) {
    for (int bx = 0; bx < scene.bnx_; ++bx) {
      const int ix0 = bx * block, iz0 = bz * block;
      const int ix1 = std::min(ix0 + block, scene.nx_), iz1 = std::min(iz0 + block, scene.nz_);
      double y_lo = kInf, y_hi = -kInf;
      for (int iz = iz0; iz <= iz1; ++iz) {
        for (int ix = ix0; ix <= ix1; ++ix) {
          y_lo = std::min(y_lo, scene.vertex_y_[iz * vx + ix]);
          y_hi = std::max(y_hi, scene.vertex_y_[iz * vx + ix]);
        }
      }
      const Eigen::Vector3d lo(scene.x0_ + ix0 * c, y_lo, scene.z0_ + iz0 * c);
      const Eigen::Vector3d hi(scene.x0_ + ix1 * c, y_hi, scene.z0_ + iz1 * c);
      if (!view.MaybeVisible(0.5 * (lo + hi), 0.5 * (hi - lo).norm())) continue;
      for (int iz = iz0; iz < iz1; ++iz) {
        for (int ix = ix0; ix < ix1; ++ix) {
          double h_lo = kInf, h_hi = -kInf;
          for (int k = 0; k < 4; ++k) {
            const double h = scene.vertex_y_[(iz + k / 2) * vx + ix + k % 2];
            h_lo = std::min(h_lo, h);
            h_hi = std::max(h_hi, h);
          }
          GroundEntry g;
          g.ix = ix;
          g.iz = iz;
          g.ground_top = scene.walk_cells_[scene.CellIndex(ix, iz)].ground_top;
          // The cell's sides as the ray walk computes them.
          g.x_lo = scene.x0_ + ix * c;
          g.x_hi = scene.x0_ + (ix + 1) * c;
          g.z_lo = scene.z0_ + iz * c;
          g.z_hi = scene.z0_ + (iz + 1) * c;
          const Eigen::Vector3d m = Eigen::Vector3d::Constant(kBoxMargin);
          const Eigen::Vector3d cell_lo = Eigen::Vector3d(g.x_lo, h_lo, g.z_lo) - m;
          const Eigen::Vector3d cell_hi = Eigen::Vector3d(g.x_hi, h_hi, g.z_hi) + m;
          if (!view.MaybeVisible(0.5 * (cell_lo + cell_hi), 0.5 * (cell_hi - cell_lo).norm())) {
            continue;
          }
          AxisBoxCorners(cell_lo, cell_hi, corners);
          if (add(corners, (kGroundCell << 30) | static_cast<uint32_t>(ground_.size()))) {
            ground_.push_back(g);
          }
        }
      }
    }
  }
}

void SceneViewBins::DealOut(std::vector<Candidate>* candidates) {
  std::sort(candidates->begin(), candidates->end(), [](const Candidate& a, const Candidate& b) {
    return a.key < b.key || (a.key == b.key && a.id < b.id);
  });
  const int tiles = tiles_x_ * tiles_y_;
  tile_start_.assign(tiles + 1, 0);
  for (const Candidate& c : *candidates) {
    for (int ty = c.ty0; ty <= c.ty1; ++ty) {
      for (int tx = c.tx0; tx <= c.tx1; ++tx) ++tile_start_[ty * tiles_x_ + tx + 1];
    }
  }
  for (int t = 0; t < tiles; ++t) tile_start_[t + 1] += tile_start_[t];
  entries_.resize(tile_start_[tiles]);
  std::vector<uint32_t> fill(tile_start_.begin(), tile_start_.end() - 1);
  for (const Candidate& c : *candidates) {
    // The largest float not above the key.
    float key = static_cast<float>(c.key);
    if (static_cast<double>(key) > c.key)
      key = std::nextafter(key, -std::numeric_limits<float>::infinity());
    for (int ty = c.ty0; ty <= c.ty1; ++ty) {
      for (int tx = c.tx0; tx <= c.tx1; ++tx) entries_[fill[ty * tiles_x_ + tx]++] = {key, c.id};
    }
  }
}

SceneViewBins::SceneViewBins(const SyntheticScene& scene, const StereoCamera& camera,
                             const Pose& T_w_cam, const ScenePrimitive* dynamic, int dynamic_count,
                             double t_min, double t_max)
    : scene_(&scene),
      dynamic_(dynamic),
      dynamic_count_(dynamic_count),
      origin_(T_w_cam.translation()),
      t_min_(t_min),
      t_max_(t_max),
      width_(camera.width),
      height_(camera.height) {
  tiles_x_ = (width_ + kTileSize - 1) >> kTileShift;
  tiles_y_ = (height_ + kTileSize - 1) >> kTileShift;
  // Hits have t > t_min, and t is the depth in this camera.
  const ViewProjector view(camera, T_w_cam, t_min * (1.0 - 1e-6));
  std::vector<Candidate> candidates;
  // Lists what lies in view with its bounds, and says whether it does.
  auto add = [&](const Eigen::Vector3d(&corners)[8], uint32_t id) {
    ScreenBounds b;
    if (!view.ProjectBox(corners, &b)) return false;
    const double key = b.key * (1.0 - 1e-9);
    if (!(key < t_max)) return false;
    const double u0 = b.u0 - kPixelMargin, u1 = b.u1 + kPixelMargin;
    const double v0 = b.v0 - kPixelMargin, v1 = b.v1 + kPixelMargin;
    if (u1 < 0.0 || v1 < 0.0 || u0 > width_ - 1 || v0 > height_ - 1) return false;
    Candidate c;
    c.key = key;
    c.id = id;
    c.tx0 = static_cast<int>(std::max(u0, 0.0)) >> kTileShift;
    c.tx1 = static_cast<int>(std::min(u1, width_ - 1.0)) >> kTileShift;
    c.ty0 = static_cast<int>(std::max(v0, 0.0)) >> kTileShift;
    c.ty1 = static_cast<int>(std::min(v1, height_ - 1.0)) >> kTileShift;
    candidates.push_back(c);
    return true;
  };

  Eigen::Vector3d corners[8];
  double radius = 0.0;
  const std::vector<ScenePrimitive>& prims = scene.primitives();
  for (size_t i = 0; i < prims.size(); ++i) {
    PrimitiveBounds(prims[i], corners, &radius);
    if (!view.MaybeVisible(prims[i].center, radius)) continue;
    add(corners, (kStatic << 30) | static_cast<uint32_t>(i));
  }
  for (int i = 0; i < dynamic_count; ++i) {
    PrimitiveBounds(dynamic[i], corners, &radius);
    if (!view.MaybeVisible(dynamic[i].center, radius)) continue;
    add(corners, (kDynamic << 30) | static_cast<uint32_t>(i));
  }
  if (scene.ground_enabled_ && !scene.ground_.empty()) AddGroundCells(view, add);
  DealOut(&candidates);
}

bool SceneViewBins::SpanOverCell(const GroundEntry& g, const Eigen::Vector3d& o,
                                 const Eigen::Vector3d& d, double inv_dx, double inv_dz,
                                 double t_min, double* ta, double* tb) {
  *ta = t_min;
  *tb = kInf;
  if (d.x() > 0.0) {
    *ta = std::max(*ta, (g.x_lo - o.x()) * inv_dx);
    *tb = std::min(*tb, (g.x_hi - o.x()) * inv_dx);
  } else if (d.x() < 0.0) {
    *ta = std::max(*ta, (g.x_hi - o.x()) * inv_dx);
    *tb = std::min(*tb, (g.x_lo - o.x()) * inv_dx);
  } else if (o.x() < g.x_lo || o.x() > g.x_hi) {
    return false;
  }
  if (d.z() > 0.0) {
    *ta = std::max(*ta, (g.z_lo - o.z()) * inv_dz);
    *tb = std::min(*tb, (g.z_hi - o.z()) * inv_dz);
  } else if (d.z() < 0.0) {
    *ta = std::max(*ta, (g.z_hi - o.z()) * inv_dz);
    *tb = std::min(*tb, (g.z_lo - o.z()) * inv_dz);
  } else if (o.z() < g.z_lo || o.z() > g.z_hi) {
    return false;
  }
  return true;
}

bool SceneViewBins::Trace(int u, int v, const Eigen::Vector3d& d, SurfaceHit* hit) const {
  const int tile = (v >> kTileShift) * tiles_x_ + (u >> kTileShift);
  const Entry* e = entries_.data() + tile_start_[tile];
  const Entry* const end = entries_.data() + tile_start_[tile + 1];
  const SyntheticScene& scene = *scene_;
  const Eigen::Vector3d& o = origin_;
  // The nearest primitive hit, and the ground hits of the cells the ray crosses.
  NearestHit nearest{t_max_};
  const double& best = nearest.t;
  constexpr int kMaxGroundHits = 16;
  GroundHit ground[kMaxGroundHits];
  int ground_hits = 0;
  double ground_best = kInf;
  double inv_dx = 0.0, inv_dz = 0.0;
  bool have_inverse = false;
  // Every entry starts at least 1e-3 before any hit it can give, so the entries beyond the
  // nearest hit so far cannot change the result (nor the order of the ground hits below).
  for (; e != end && e->key < std::min(best, ground_best); ++e) {
    const uint32_t kind = e->id >> 30, index = e->id & 0x3fffffffU;
    const int i = static_cast<int>(index);
    // Exact ties (coplanar faces of overlapping primitives, e.g. the tops of two moving cars
    // passing through each other) go to whichever SyntheticScene::Trace tests first: the
    // dynamic primitives before everything else, lower indices first.
    if (kind == kStatic) {
      const double t = scene.primitives_[index].Intersect(o, d, t_min_);
      if (t < best ||
          (t == best && nearest.primitive >= 0 && !nearest.dynamic && i < nearest.primitive)) {
        nearest = {t, i, false};
      }
    } else if (kind == kDynamic) {
      const double t = dynamic_[index].Intersect(o, d, t_min_);
      if (t < best || (t == best && nearest.primitive != SurfaceHit::kNone &&
                       (!nearest.dynamic || i < nearest.primitive))) {
        nearest = {t, i, true};
      }
    } else {
      const GroundEntry& g = ground_[index];
      if (!have_inverse) {
        inv_dx = d.x() != 0.0 ? 1.0 / d.x() : kInf;
        inv_dz = d.z() != 0.0 ? 1.0 / d.z() : kInf;
        have_inverse = true;
      }
      double ta, tb;
      if (!SpanOverCell(g, o, d, inv_dx, inv_dz, t_min_, &ta, &tb)) continue;
      // A primitive hit before the cell ends the walk before it.
      if (ta > tb || ta > best) continue;
      // The ray passes above the cell's ground.
      if (std::max(o.y() + d.y() * ta, o.y() + d.y() * tb) < g.ground_top) continue;
      double t = t_max_;
      if (!scene.GroundCellHit(g.ix, g.iz, o, d, t_min_, ta, tb, &t)) continue;
      if (ground_hits == kMaxGroundHits) {
        return scene.Trace(o, d, t_min_, t_max_, dynamic_, dynamic_count_, hit);
      }
      ground[ground_hits++] = {ta, t};
      ground_best = std::min(ground_best, t);
    }
  }
  if (ground_hits > 0) TakeGroundHits(ground, ground_hits, &nearest);
  if (nearest.primitive == SurfaceHit::kNone) return false;
  hit->t = best;
  hit->primitive = nearest.primitive;
  hit->dynamic = nearest.dynamic;
  if (nearest.primitive == SurfaceHit::kGround) {
    scene.FillGroundHit(o, d, hit);
  } else {
    scene.FillHit(
        nearest.dynamic ? dynamic_[nearest.primitive] : scene.primitives_[nearest.primitive], o, d,
        hit);
  }
  return true;
}

}  // namespace stereovo
