#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "synth/scene.h"

namespace stereovo {

// Screen-space acceleration of the rays through the pixels of one pinhole view. Every static
// primitive, dynamic primitive and ground cell in front of the camera is projected once per
// view; each tile of pixels lists those whose projected bounds reach it, nearest first. The ray
// of a pixel tests its tile's list and stops at the first entry that starts beyond its hit,
// instead of walking the scene grid from the camera. Trace finds the same hit as
// SyntheticScene::Trace: the same primitive tests and ground cell tests give the same t, and the
// nearest of them is taken.
class SceneViewBins {
 public:
  static constexpr int kTileShift = 4;  // tiles of 16 x 16 pixels
  static constexpr int kTileSize = 1 << kTileShift;

  // Pixel (u, v) sees along T_w_cam.linear() * ((u - cx) / fx, (v - cy) / fy, 1) from
  // T_w_cam.translation(). `dynamic` must outlive the bins.
  SceneViewBins(const SyntheticScene& scene, const StereoCamera& camera, const Pose& T_w_cam,
                const ScenePrimitive* dynamic, int dynamic_count, double t_min, double t_max);

  // SyntheticScene::Trace(origin, d, t_min, t_max, dynamic, dynamic_count, hit) for the ray of
  // pixel (u, v), with d its direction above as the caller computes it (any rounding).
  bool Trace(int u, int v, const Eigen::Vector3d& d, SurfaceHit* hit) const;

  // Entries listed over all tiles (for tests and tuning).
  size_t entries() const { return entries_.size(); }

 private:
  struct Entry {
    float key;    // lower bound of the depth (ray parameter) of any hit
    uint32_t id;  // kind in the top two bits, index in the rest
  };
  // A ground cell with the x-z rectangle the ray walk uses for it.
  struct GroundEntry {
    int ix, iz;
    float ground_top;
    double x_lo, x_hi, z_lo, z_hi;
  };
  static constexpr uint32_t kStatic = 0, kDynamic = 1, kGroundCell = 2;
  // Something in view: the least depth of its bounds and the tiles they reach.
  struct Candidate {
    double key;
    uint32_t id;
    int tx0, tx1, ty0, ty1;
  };

  // Passes the ground cells in `view` to add(corners, id), listing those it takes in ground_.
  template <typename View, typename Add>
  void AddGroundCells(const View& view, Add&& add);
  // The tiles' lists of entries: the candidates sorted once, nearest first, then dealt out.
  void DealOut(std::vector<Candidate>* candidates);
  // [*ta, *tb]: the part from t_min on of the ray over the x-z rectangle of `g` as the ray walk
  // computes it; false when the ray runs parallel to the rectangle's side, outside it.
  static bool SpanOverCell(const GroundEntry& g, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                           double inv_dx, double inv_dz, double t_min, double* ta, double* tb);

  const SyntheticScene* scene_ = nullptr;
  const ScenePrimitive* dynamic_ = nullptr;
  int dynamic_count_ = 0;
  Eigen::Vector3d origin_ = Eigen::Vector3d::Zero();
  double t_min_ = 0.0, t_max_ = 0.0;
  int width_ = 0, height_ = 0;
  int tiles_x_ = 0, tiles_y_ = 0;
  std::vector<uint32_t> tile_start_;  // tiles_x * tiles_y + 1
  std::vector<Entry> entries_;
  std::vector<GroundEntry> ground_;
};

}  // namespace stereovo
