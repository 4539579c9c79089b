#include "synth/courtyard.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/util/error.h"
#include "synth/procedural_texture.h"
#include "synth/seeded_random.h"

namespace stereovo {

namespace {

// Distance in x-z from point p to the axis-aligned rectangle (min x, min z, max x, max z).
double RectDistance(const Eigen::Vector2d& p, const Eigen::Vector4d& b) {
  const double ex = std::max({b[0] - p.x(), 0.0, p.x() - b[2]});
  const double ez = std::max({b[1] - p.y(), 0.0, p.y() - b[3]});
  return std::sqrt(ex * ex + ez * ez);
}

// The interior objects: each kept clear of the path, of the other objects and inside the walls.
class Placer {
 public:
  Placer(const CourtyardOptions& yard, const std::vector<Eigen::Vector2d>& path, double clearance)
      : yard_(yard), path_(path), clearance_(clearance) {}

  // Adds the group (e.g. a car's body and cabin) when all of it fits.
  bool Add(std::initializer_list<ScenePrimitive> group, std::vector<ScenePrimitive>* out) {
    for (const ScenePrimitive& p : group) {
      const Eigen::Vector4d b = p.FootprintBounds();
      if (b[0] < -0.5 * yard_.width || b[2] > 0.5 * yard_.width || b[1] < -0.5 * yard_.depth ||
          b[3] > 0.5 * yard_.depth) {
        return false;
      }
      // The path is sampled every few centimetres; the margin covers the gaps.
      for (const Eigen::Vector2d& q : path_) {
        if (RectDistance(q, b) < clearance_) return false;
      }
      for (const Eigen::Vector4d& o : placed_) {
        if (b[0] < o[2] + 0.3 && o[0] < b[2] + 0.3 && b[1] < o[3] + 0.3 && o[1] < b[3] + 0.3) {
          return false;
        }
      }
    }
    Eigen::Vector4d all(HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL);
    for (const ScenePrimitive& p : group) {
      const Eigen::Vector4d b = p.FootprintBounds();
      all = Eigen::Vector4d(std::min(all[0], b[0]), std::min(all[1], b[1]), std::max(all[2], b[2]),
                            std::max(all[3], b[3]));
      out->push_back(p);
    }
    placed_.push_back(all);
    return true;
  }

 private:
  const CourtyardOptions& yard_;
  const std::vector<Eigen::Vector2d>& path_;
  double clearance_;
  std::vector<Eigen::Vector4d> placed_;
};

}  // namespace

void CourtyardOptions::Validate() const {
  if (!(width >= 8.0 && width <= 100.0)) {
    ThrowOptionError(&width, "must be within [8, 100] m, got " + std::to_string(width));
  }
  if (!(depth >= 8.0 && depth <= 100.0)) {
    ThrowOptionError(&depth, "must be within [8, 100] m, got " + std::to_string(depth));
  }
}

SyntheticWorld CourtyardWorld(const CourtyardOptions& options,
                              const std::vector<Eigen::Vector2d>& keep_clear, double clearance,
                              uint64_t seed) {
  options.Validate();
  SeededRandom rng(HashU64(seed, 0x79617264ULL));
  const double hw = 0.5 * options.width, hd = 0.5 * options.depth;
  std::vector<ScenePrimitive> prims;

  // Buildings around the yard, 6 m deep, their facades the yard's walls (1 m buried, as in the
  // street). The east and west rows run past the corners. Most are brick (even seeds).
  constexpr double kBuildingDepth = 6.0;
  auto row = [&](double length, double yaw, const Eigen::Vector2d& start,
                 const Eigen::Vector2d& along, const Eigen::Vector2d& outward) {
    double s = 0.0;
    while (s < length - 1e-9) {
      const double len = std::min(length - s, rng.Uniform(5.0, 11.0));
      const double height = rng.Uniform(5.0, 14.0);
      const Eigen::Vector2d c = start + (s + 0.5 * len) * along + 0.5 * kBuildingDepth * outward;
      uint32_t texture = rng.Seed();
      if (rng.Chance(0.75)) texture &= ~1U;
      ScenePrimitive b = ScenePrimitive::Box({c.x(), -0.5 * height + 1.0, c.y()},
                                             {0.5 * len, 0.5 * height + 1.0, 0.5 * kBuildingDepth},
                                             yaw, Material::kFacade,
                                             static_cast<float>(rng.Uniform(0.45, 0.85)), texture);
      b.param0 = static_cast<float>(rng.Uniform(2.2, 3.8));  // window spacing
      b.param1 = static_cast<float>(rng.Uniform(2.8, 3.5));  // floor height
      prims.push_back(b);
      s += len;
    }
  };
  const double span_z = options.depth + 2.0 * kBuildingDepth;
  row(options.width, 0.0, {-hw, hd}, {1.0, 0.0}, {0.0, 1.0});                     // north
  row(options.width, 0.0, {-hw, -hd}, {1.0, 0.0}, {0.0, -1.0});                   // south
  row(span_z, 0.5 * M_PI, {hw, -hd - kBuildingDepth}, {0.0, 1.0}, {1.0, 0.0});    // east
  row(span_z, 0.5 * M_PI, {-hw, -hd - kBuildingDepth}, {0.0, 1.0}, {-1.0, 0.0});  // west

  Placer placer(options, keep_clear, clearance);
  auto crate = [&](double x, double z, double size, double yaw) {
    const double h = size * rng.Uniform(0.6, 1.1);
    const Material m = rng.Chance(0.75) ? Material::kTestPattern : Material::kWall;
    return placer.Add(
        {ScenePrimitive::Box({x, -0.5 * h, z}, {0.5 * size, 0.5 * h, 0.4 * size}, yaw, m,
                             static_cast<float>(rng.Uniform(0.4, 0.8)), rng.Seed())},
        &prims);
  };

  // The middle: a tree and crates around it.
  {
    const double trunk_h = rng.Uniform(2.4, 3.0);
    const double radius = rng.Uniform(0.7, 0.9);
    const double x = rng.Uniform(-0.15, 0.15) * hw, z = rng.Uniform(-0.05, 0.05) * hd;
    placer.Add({ScenePrimitive::Cylinder(x, z, -trunk_h - 0.5 * radius, 0.0, rng.Uniform(0.12, 0.2),
                                         Material::kBark,
                                         static_cast<float>(rng.Uniform(0.25, 0.35)), rng.Seed()),
                ScenePrimitive::Sphere({x, -trunk_h - 0.7 * radius, z}, radius, Material::kFoliage,
                                       static_cast<float>(rng.Uniform(0.3, 0.45)), rng.Seed())},
               &prims);
  }
  for (int k = 0; k < 40; ++k) {
    crate(rng.Uniform(-0.4, 0.4) * hw, rng.Uniform(-0.25, 0.25) * hd, rng.Uniform(0.4, 0.8),
          rng.Uniform(-0.5, 0.5));
  }
  // A car parked along the east or west wall.
  {
    const double len = rng.Uniform(3.8, 4.5);
    const double x = (rng.Chance(0.5) ? 1.0 : -1.0) * (hw - 1.2);
    const double z = rng.Uniform(-0.3, 0.3) * hd;
    const float color = static_cast<float>(rng.Uniform(0.2, 0.8));
    const uint32_t s = rng.Seed();
    const double yaw = 0.5 * M_PI;
    placer.Add({ScenePrimitive::Box({x, -0.45, z}, {0.5 * len, 0.55, 0.85}, yaw, Material::kCarBody,
                                    color, s),
                ScenePrimitive::Box({x, -1.25, z - 0.1 * len}, {0.28 * len, 0.27, 0.75}, yaw,
                                    Material::kCarGlass, color, s)},
               &prims);
  }

  // Along the walls: crates, planters (low walls) and lamp posts.
  for (int k = 0; k < 40; ++k) {
    const int side = static_cast<int>(rng.Uniform(0.0, 4.0));
    const double t = rng.Uniform(-0.9, 0.9), off = rng.Uniform(0.4, 1.2);
    const bool x_wall = side < 2;  // a wall at x = +-hw
    const double sign = side % 2 == 0 ? 1.0 : -1.0;
    const double x = x_wall ? sign * (hw - off) : t * hw;
    const double z = x_wall ? t * hd : sign * (hd - off);
    const double yaw = x_wall ? 0.5 * M_PI : 0.0;
    const double r = rng.Uniform(0.0, 1.0);
    if (r < 0.5) {
      crate(x, z, rng.Uniform(0.6, 1.4), yaw + rng.Uniform(-0.2, 0.2));
    } else if (r < 0.8) {
      const double len = rng.Uniform(1.5, 3.5), h = rng.Uniform(0.5, 1.0);
      placer.Add(
          {ScenePrimitive::Box({x, -0.5 * h, z}, {0.5 * len, 0.5 * h, 0.35}, yaw, Material::kWall,
                               static_cast<float>(rng.Uniform(0.4, 0.8)), rng.Seed())},
          &prims);
    } else {
      placer.Add({ScenePrimitive::Cylinder(x, z, -rng.Uniform(3.5, 4.5), 0.0,
                                           rng.Uniform(0.06, 0.1), Material::kMetal,
                                           static_cast<float>(rng.Uniform(0.3, 0.6)), rng.Seed())},
                 &prims);
    }
  }

  GroundSpec ground;
  ground.enabled = true;
  ground.default_y = 0.0;
  SceneGridOptions grid;
  grid.cell_size = 4.0;
  grid.margin = 20.0;
  return SyntheticWorld::FromPrimitives(std::move(prims), ground, seed, grid);
}

}  // namespace stereovo
