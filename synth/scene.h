#pragma once

#include <cmath>
#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>

namespace stereovo {

// Geometry of the synthetic world: analytic solids, a triangulated ground height field, the road
// centre line and a two-level uniform grid over x-z that the ray caster walks (DDA). The world
// frame is the first camera's: x right, y down, z forward.

enum class PrimitiveKind : uint8_t { kBox, kCylinder, kSphere };

enum class Material : uint8_t {
  kGround,
  kFacade,
  kCarBody,
  kCarGlass,
  kWall,
  kBark,
  kFoliage,
  kMetal,
  kTestPattern,
  kSign,  // a road sign board: lettering on the face towards -u (face 1), plain elsewhere
};

struct ScenePrimitive {
  PrimitiveKind kind = PrimitiveKind::kBox;
  Material material = Material::kTestPattern;
  uint32_t seed = 0;    // per-object texture seed
  float albedo = 0.5f;  // mean reflectance, [0, 1]
  // Material parameters. Facade: window spacing, floor height in param1. Foliage: param0 != 0
  // fixes the leaf texture to the primitive (coordinates from its centre) instead of the world,
  // so that a copy of the crown elsewhere looks the same.
  float param0 = 0.0f;
  float param1 = 0.0f;
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // Box: half extents along its local axes (u, y, w). Cylinder (vertical): (radius, half height,
  // radius). Sphere: (radius, radius, radius).
  Eigen::Vector3d half = Eigen::Vector3d::Ones();
  // Box only: local u axis = (cos_yaw, 0, sin_yaw), local w axis = (-sin_yaw, 0, cos_yaw).
  double cos_yaw = 1.0;
  double sin_yaw = 0.0;

  static ScenePrimitive Box(const Eigen::Vector3d& center, const Eigen::Vector3d& half, double yaw,
                            Material material, float albedo, uint32_t seed);
  static ScenePrimitive Cylinder(double x, double z, double y_top, double y_bottom, double radius,
                                 Material material, float albedo, uint32_t seed);
  static ScenePrimitive Sphere(const Eigen::Vector3d& center, double radius, Material material,
                               float albedo, uint32_t seed);

  double TopY() const { return center.y() - half.y(); }  // smallest y (highest point)
  // Footprint bounds in x-z: (min x, min z, max x, max z).
  Eigen::Vector4d FootprintBounds() const;
  // Ray parameter of the first intersection with t > t_min, or +infinity.
  double Intersect(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min) const;
};

// One piece of the road centre line, on the ground, for the road markings.
struct RoadSegment {
  Eigen::Vector2d a = Eigen::Vector2d::Zero();  // (x, z)
  Eigen::Vector2d b = Eigen::Vector2d::Zero();
  double s0 = 0.0;  // arc length at a
  // The road's cross-section here: an index into GroundSpec::cross_sections (unused without).
  uint8_t profile = 0;
  // Filled by SyntheticScene.
  double length = 0.0;
  double inv_length2 = 0.0;
};

struct SurfaceHit {
  static constexpr int kNone = -1;
  static constexpr int kGround = -2;
  double t = 0.0;         // ray parameter
  int primitive = kNone;  // index into the primitives, kGround, or kNone (background)
  bool dynamic = false;   // primitive indexes the dynamic list passed to Trace()
  Eigen::Vector3d point = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();  // unit, facing the ray
  Eigen::Vector2d uv = Eigen::Vector2d::Zero();      // surface coordinates, metres
  int face = 0;  // box: 0/1 = +-u, 2/3 = +-y (top, bottom), 4/5 = +-w; cylinder: 2 = top cap
};

struct SceneGridOptions {
  double cell_size = 8.0;    // metres
  double margin = 150.0;     // ground and grid extend this far beyond the content
  double road_reach = 10.0;  // road segments are listed in cells closer than this
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// What covers the ground in a band of a road's cross-section.
enum class GroundCover : uint8_t {
  kAsphalt,  // carriageway and shoulders
  kGrass,    // verges and the median strip
  kFields,   // the open country beyond the road (also wherever no band applies)
};

// A band of the cross-section, lateral offsets from the road's centre line (positive to the
// right of its direction).
struct RoadBand {
  double lateral_lo = 0.0, lateral_hi = 0.0;
  GroundCover cover = GroundCover::kAsphalt;
};

// A painted line along the road, centred at `lateral`; dashed when duty < 1 (dashes of
// duty * period metres every period metres of arc length).
struct RoadLine {
  double lateral = 0.0;
  double width = 0.15;
  double period = 1.0;
  double duty = 1.0;
};

// The ground across a road: bands of cover and painted lines over them.
struct RoadCrossSection {
  std::vector<RoadBand> bands;
  std::vector<RoadLine> lines;
};

struct GroundSpec {
  bool enabled = true;
  double default_y = 1.65;  // used when there are no anchors
  // A polyline of points (x, y_ground, z) the ground passes through (the road under the path);
  // elsewhere the ground takes the height of the nearest point of the polyline.
  std::vector<Eigen::Vector3d> anchors;
  // Metres the ground rises at (x, z) above that height (hills; 0 on the road), evaluated at the
  // ground's vertices when the scene is built. Empty: no relief.
  std::function<double(double x, double z)> relief;
  // The look of the ground near the road, by RoadSegment::profile. Empty: the street's lanes,
  // parking strips and sidewalks (materials.cc).
  std::vector<RoadCrossSection> cross_sections;
  // > 0 (the street without cross-sections only): where a road is near, the street's ground
  // texture is laid in road coordinates, (arc length modulo this period, lateral offset), rather
  // than in world x-z, so that it repeats every texture_period metres along the road.
  double texture_period = 0.0;
};

class SyntheticScene {
 public:
  SyntheticScene() = default;
  // `extra_points` (x, z) are included in the grid (e.g. every camera centre).
  SyntheticScene(std::vector<ScenePrimitive> primitives, std::vector<RoadSegment> road,
                 const GroundSpec& ground, const std::vector<Eigen::Vector2d>& extra_points,
                 const SceneGridOptions& options = {});

  // Nearest hit with t in (t_min, t_max) of the ray o + t d (d need not be unit length),
  // against the static content and `dynamic` (a few extra primitives, e.g. moving cars).
  // Returns false when nothing is hit (the ray sees the background).
  bool Trace(const Eigen::Vector3d& o, const Eigen::Vector3d& d, double t_min, double t_max,
             const ScenePrimitive* dynamic, int dynamic_count, SurfaceHit* hit) const;

  // Signed lateral offset (positive to the right of the direction of travel) and arc length of
  // the nearest road segment listed in the cell of (x, z), and that segment's profile when
  // `profile` is given. False when no road is near.
  bool NearestRoad(double x, double z, double* lateral, double* arc_length,
                   int* profile = nullptr) const;

  // Height (y) of the ground at (x, z); default_y outside the grid or without ground.
  double GroundY(double x, double z) const;

  const std::vector<ScenePrimitive>& primitives() const { return primitives_; }
  const std::vector<RoadSegment>& road() const { return road_; }
  const std::vector<RoadCrossSection>& cross_sections() const { return cross_sections_; }
  double ground_texture_period() const { return ground_texture_period_; }
  bool has_ground() const { return ground_enabled_; }
  int cells_x() const { return nx_; }
  int cells_z() const { return nz_; }

 private:
  struct GroundCell {
    // Two triangles, each the plane y = c0 + cx * x + cz * z. Triangle 0: local fx >= fz.
    double c[2][3];
    Eigen::Vector3d normal[2];  // unit (cx, -1, cz) of each triangle
  };
  friend class SceneViewBins;
  int CellIndex(int ix, int iz) const { return iz * nx_ + ix; }
  // The ground part of the ray walk's visit of cell (ix, iz), which the ray crosses for t in
  // [ta, tb]: a triangle of the cell hit at t in (t_min, *best), within 1e-6 of [ta, tb], lowers
  // *best. Shared by Trace and SceneViewBins, so that both compute the same t.
  bool GroundCellHit(int ix, int iz, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
                     double t_min, double ta, double tb, double* best) const {
    const GroundCell& g = ground_[CellIndex(ix, iz)];
    bool found = false;
    for (int k = 0; k < 2; ++k) {
      const double* p = g.c[k];
      const double den = d.y() - p[1] * d.x() - p[2] * d.z();
      if (std::abs(den) < 1e-15) continue;
      const double t = (p[0] + p[1] * o.x() + p[2] * o.z() - o.y()) / den;
      if (t <= t_min || t >= *best || t < ta - 1e-6 || t > tb + 1e-6) continue;
      const double fx = (o.x() + t * d.x() - x0_) * inv_cell_ - ix;
      const double fz = (o.z() + t * d.z() - z0_) * inv_cell_ - iz;
      if ((k == 0) == (fx >= fz)) {
        *best = t;
        found = true;
      }
    }
    return found;
  }
  void BuildGround(const GroundSpec& ground);
  void FillHit(const ScenePrimitive& p, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
               SurfaceHit* hit) const;
  void FillGroundHit(const Eigen::Vector3d& o, const Eigen::Vector3d& d, SurfaceHit* hit) const;

  std::vector<ScenePrimitive> primitives_;
  std::vector<RoadSegment> road_;
  std::vector<RoadCrossSection> cross_sections_;
  double ground_texture_period_ = 0.0;
  SceneGridOptions options_;
  bool ground_enabled_ = false;
  double default_ground_y_ = 1.65;
  double inv_cell_ = 1.0 / 8.0;  // 1 / cell_size (exact for a power-of-two cell size)
  double x0_ = 0.0, z0_ = 0.0;   // grid origin
  int nx_ = 0, nz_ = 0;          // cells
  int bnx_ = 0, bnz_ = 0;        // blocks of kBlock x kBlock cells
  static constexpr int kBlock = 8;
  // Road segments for NearestRoad, per sub-cell (kRoadSub x kRoadSub per cell, x fastest): the
  // cell's first sub-cell range in road_sub_start_ (kNoRoad: no road near the cell).
  static constexpr int kRoadSub = 4;
  static constexpr uint32_t kNoRoad = 0xffffffffU;
  std::vector<uint32_t> road_sub_base_;
  std::vector<uint32_t> road_sub_start_, road_sub_items_;
  std::vector<float> block_top_;  // smallest y of anything in the block
  // Per primitive listed in a cell, in cell order, packed for the ray walk (no indirection): the
  // primitive's top (smallest y), x-z centre and squared x-z bounding radius (with a margin,
  // for a conservative reject), and its index.
  struct CullInfo {
    double top_y, cx, cz, r2;
    uint32_t index;
  };
  std::vector<CullInfo> cell_cull_;
  // What the ray walk reads of a cell: the smallest y of anything in it and of its ground, and
  // the range of its entries in cell_cull_.
  struct WalkCell {
    float top, ground_top;
    uint32_t items_begin, items_end;
  };
  std::vector<WalkCell> walk_cells_;
  std::vector<double> vertex_y_;  // (nx + 1) * (nz + 1) ground heights
  std::vector<GroundCell> ground_;
  double global_top_ = 0.0;
};

}  // namespace stereovo
