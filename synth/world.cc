#include "synth/world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>

#include "core/util/error.h"
#include "synth/path_clearance.h"
#include "synth/procedural_texture.h"
#include "synth/seeded_random.h"

namespace stereovo {

namespace {

void CheckProbability(const double& p) {
  if (!(p >= 0.0 && p <= 1.0)) {
    ThrowOptionError(&p, "must be within [0, 1], got " + std::to_string(p));
  }
}

}  // namespace

void SyntheticWorldOptions::Validate() const {
  if (!(camera_height > 0.1 && camera_height < 100.0)) {
    ThrowOptionError(&camera_height,
                     "must be within (0.1, 100) m, got " + std::to_string(camera_height));
  }
  if (moving_objects < 0 || moving_objects > 1000) {
    ThrowOptionError(&moving_objects,
                     "must be within [0, 1000], got " + std::to_string(moving_objects));
  }
  if (!(road_extension >= 0.0 && road_extension < 1e4)) {
    ThrowOptionError(&road_extension, "must be within [0, 1e4) m");
  }
  if (!(object_clearance >= 0.0 && object_clearance < 100.0)) {
    ThrowOptionError(&object_clearance, "must be within [0, 100) m");
  }
  CheckProbability(building_probability);
  CheckProbability(parked_car_probability);
  if (!(frame_interval > 0.0 && frame_interval < 10.0)) {
    ThrowOptionError(&frame_interval, "the frame interval must be within (0, 10) s");
  }
  grid.Validate();
}

RoadPath::RoadPath(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  arc_.resize(points_.size(), 0.0);
  for (size_t i = 1; i < points_.size(); ++i) {
    const Eigen::Vector2d d(points_[i].x() - points_[i - 1].x(),
                            points_[i].z() - points_[i - 1].z());
    arc_[i] = arc_[i - 1] + d.norm();
  }
}

size_t RoadPath::SegmentAt(double s) const {
  if (points_.size() < 2) return 0;
  const auto it = std::upper_bound(arc_.begin(), arc_.end(), s);
  const size_t i = it == arc_.begin() ? 0 : static_cast<size_t>(it - arc_.begin()) - 1;
  return std::min(i, points_.size() - 2);
}

Eigen::Vector3d RoadPath::PointAt(double s) const {
  if (points_.empty()) return Eigen::Vector3d::Zero();
  if (points_.size() == 1) return points_[0];
  const size_t i = SegmentAt(s);
  const double len = arc_[i + 1] - arc_[i];
  const double u = len > 0 ? std::clamp((s - arc_[i]) / len, 0.0, 1.0) : 0.0;
  return points_[i] + u * (points_[i + 1] - points_[i]);
}

Eigen::Vector2d RoadPath::TangentAt(double s) const {
  if (points_.size() < 2) return {0.0, 1.0};
  const size_t i = SegmentAt(s);
  const Eigen::Vector2d d(points_[i + 1].x() - points_[i].x(), points_[i + 1].z() - points_[i].z());
  const double n = d.norm();
  return n > 0 ? Eigen::Vector2d(d / n) : Eigen::Vector2d(0.0, 1.0);
}

std::vector<Eigen::Vector3d> RoadPointsAlongPath(const std::vector<Pose>& T_w_c,
                                                 double camera_height, double extension) {
  if (T_w_c.empty()) ThrowInputError("synthetic world", 0, "the camera path is empty");
  const Eigen::Vector3d down(0.0, camera_height, 0.0);

  // Ground points under the cameras, at least 2 m apart, and the road beyond both ends.
  std::vector<Eigen::Vector3d> ground;
  for (const Pose& T : T_w_c) {
    const Eigen::Vector3d g = T * down;
    if (ground.empty() ||
        Eigen::Vector2d(g.x() - ground.back().x(), g.z() - ground.back().z()).norm() >= 2.0) {
      ground.push_back(g);
    }
  }
  auto flat_dir = [](const Eigen::Vector3d& v) {
    Eigen::Vector2d d(v.x(), v.z());
    return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(0.0, 1.0);
  };
  const Eigen::Vector2d dir_start = ground.size() >= 2 ? flat_dir(ground[1] - ground[0])
                                                       : flat_dir(T_w_c.front().linear().col(2));
  const Eigen::Vector2d dir_end = ground.size() >= 2
                                      ? flat_dir(ground.back() - ground[ground.size() - 2])
                                      : flat_dir(T_w_c.back().linear().col(2));
  // The extensions stop before they come near another part of the path (whose ground may lie
  // at another height).
  auto near_path = [&](const Eigen::Vector3d& q, size_t skip_from, size_t skip_to) {
    for (size_t i = 0; i < ground.size(); ++i) {
      if (i >= skip_from && i < skip_to) continue;
      if (Eigen::Vector2d(q.x() - ground[i].x(), q.z() - ground[i].z()).norm() < 25.0) return true;
    }
    return false;
  };
  const int steps = static_cast<int>(std::ceil(extension / 4.0));
  const size_t skip = 40;  // ground points (>= 80 m) next to the end being extended
  std::vector<Eigen::Vector3d> before, after;
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d q =
        ground.front() -
        (extension * k / steps) * Eigen::Vector3d(dir_start.x(), 0.0, dir_start.y());
    if (near_path(q, 0, skip)) break;
    before.push_back(q);
  }
  for (int k = 1; k <= steps; ++k) {
    const Eigen::Vector3d q =
        ground.back() + (extension * k / steps) * Eigen::Vector3d(dir_end.x(), 0.0, dir_end.y());
    if (near_path(q, ground.size() > skip ? ground.size() - skip : 0, ground.size())) break;
    after.push_back(q);
  }
  std::vector<Eigen::Vector3d> points(before.rbegin(), before.rend());
  points.insert(points.end(), ground.begin(), ground.end());
  points.insert(points.end(), after.begin(), after.end());
  return points;
}

std::vector<RoadSegment> CentreLineSegments(const RoadPath& road) {
  const std::vector<Eigen::Vector3d>& points = road.points();
  std::vector<RoadSegment> segments;
  for (size_t i = 0; i + 1 < points.size(); ++i) {
    RoadSegment s;
    s.a = {points[i].x(), points[i].z()};
    s.b = {points[i + 1].x(), points[i + 1].z()};
    s.s0 = road.arc()[i];
    segments.push_back(s);
  }
  return segments;
}

SyntheticWorld SyntheticWorld::FromPrimitives(std::vector<ScenePrimitive> primitives,
                                              const GroundSpec& ground, uint64_t seed,
                                              const SceneGridOptions& grid) {
  SyntheticWorld world;
  world.seed_ = seed;
  world.scene_ = SyntheticScene(std::move(primitives), {}, ground, {{0.0, 0.0}}, grid);
  return world;
}

SyntheticWorld SyntheticWorld::FromParts(SyntheticScene scene, RoadPath road,
                                         std::vector<RoadMover> movers, double frame_interval,
                                         uint64_t seed) {
  SyntheticWorld world;
  world.scene_ = std::move(scene);
  world.road_ = std::move(road);
  world.movers_ = std::move(movers);
  world.frame_interval_ = frame_interval;
  world.seed_ = seed;
  return world;
}

SyntheticWorld SyntheticWorld::AlongPath(const std::vector<Pose>& T_w_c,
                                         const SyntheticWorldOptions& options) {
  options.Validate();
  if (T_w_c.empty()) ThrowInputError("synthetic world", 0, "the camera path is empty");
  SyntheticWorld world;
  world.seed_ = options.seed;
  world.frame_interval_ = options.frame_interval;
  const std::vector<Eigen::Vector3d> points =
      RoadPointsAlongPath(T_w_c, options.camera_height, options.road_extension);
  world.road_ = RoadPath(points);
  const RoadPath& road = world.road_;
  const double length = road.length();

  std::vector<RoadSegment> segments = CentreLineSegments(road);

  // Roadside objects, lot by lot on each side.
  SeededRandom rng(HashU64(options.seed, 0x776f726c64ULL));
  PathClearance clearance(road);
  const double min_clear = options.object_clearance;
  std::vector<ScenePrimitive> prims;
  auto add = [&](const ScenePrimitive& p, double clear) {
    if (!clearance.Clear(p, std::max(clear, min_clear))) return false;
    prims.push_back(p);
    return true;
  };
  struct Frame {
    Eigen::Vector3d p;  // ground point on the centre line
    Eigen::Vector2d t;  // tangent
    Eigen::Vector2d n;  // normal towards the side
    double yaw;         // of a box whose u axis is the tangent
  };
  auto frame_at = [&](double s, int side) {
    Frame f;
    f.p = road.PointAt(s);
    f.t = road.TangentAt(s);
    f.n = side * Eigen::Vector2d(f.t.y(), -f.t.x());
    f.yaw = std::atan2(f.t.y(), f.t.x());
    return f;
  };
  auto at = [](const Frame& f, double along, double lateral, double y) {
    return Eigen::Vector3d(f.p.x() + along * f.t.x() + lateral * f.n.x(), y,
                           f.p.z() + along * f.t.y() + lateral * f.n.y());
  };
  auto building = [&](const Frame& f, double setback, double depth, double len, double height,
                      double clear) {
    const float albedo = static_cast<float>(rng.Uniform(0.3, 0.85));
    ScenePrimitive b = ScenePrimitive::Box(
        at(f, 0.0, setback + 0.5 * depth, f.p.y() - 0.5 * height + 1.0),
        {0.5 * len, 0.5 * height + 1.0, 0.5 * depth}, f.yaw, Material::kFacade, albedo, rng.Seed());
    b.param0 = static_cast<float>(rng.Uniform(2.2, 3.8));  // window spacing
    b.param1 = static_cast<float>(rng.Uniform(2.8, 3.5));  // floor height
    return add(b, clear);
  };
  auto tree = [&](const Frame& f, double along, double lateral, double clear) {
    const double trunk_h = rng.Uniform(2.0, 3.8);
    const double radius = rng.Uniform(1.3, 3.0);
    const Eigen::Vector3d base = at(f, along, lateral, f.p.y());
    const ScenePrimitive canopy = ScenePrimitive::Sphere(
        {base.x(), base.y() - trunk_h - 0.7 * radius, base.z()}, radius, Material::kFoliage,
        static_cast<float>(rng.Uniform(0.25, 0.45)), rng.Seed());
    const ScenePrimitive trunk =
        ScenePrimitive::Cylinder(base.x(), base.z(), base.y() - trunk_h - 0.5 * radius,
                                 base.y() + 0.5, rng.Uniform(0.12, 0.3), Material::kBark,
                                 static_cast<float>(rng.Uniform(0.2, 0.35)), rng.Seed());
    // A second, smaller lobe makes the crown less of a ball.
    const double a = rng.Uniform(0.0, 2.0 * M_PI);
    const ScenePrimitive lobe = ScenePrimitive::Sphere(
        canopy.center + radius * Eigen::Vector3d(0.55 * std::cos(a), rng.Uniform(-0.5, 0.1),
                                                 0.55 * std::sin(a)),
        radius * rng.Uniform(0.5, 0.75), Material::kFoliage, canopy.albedo, rng.Seed());
    if (!clearance.Clear(canopy, min_clear) || !clearance.Clear(lobe, min_clear) ||
        !clearance.Clear(trunk, clear)) {
      return;
    }
    prims.push_back(trunk);
    prims.push_back(canopy);
    prims.push_back(lobe);
  };
  for (int side : {1, -1}) {
    double s = rng.Uniform(0.0, 8.0);
    while (s < length) {
      const double lot = rng.Uniform(10.0, 26.0);
      const Frame f = frame_at(s + 0.5 * lot, side);
      const double r = rng.Uniform(0.0, 1.0);
      if (r < options.building_probability) {
        const double setback = rng.Uniform(9.5, 15.0);
        const double depth = rng.Uniform(8.0, 16.0);
        const double len = lot - rng.Uniform(0.3, 3.0);
        const double height = rng.Uniform(6.0, 24.0);
        bool placed = false;
        for (int attempt = 0; attempt < 3 && !placed; ++attempt) {
          placed = building(f, setback + 4.0 * attempt, depth, len, height, 8.0);
        }
        if (rng.Chance(0.6)) {
          building(f, setback + depth + rng.Uniform(4.0, 25.0), rng.Uniform(10.0, 20.0),
                   lot * rng.Uniform(0.8, 1.5), rng.Uniform(10.0, 35.0), 8.0);
        }
      } else if (r < options.building_probability + 0.5 * (1.0 - options.building_probability)) {
        if (rng.Chance(0.7)) {
          const double height = rng.Uniform(0.8, 2.4);
          ScenePrimitive w = ScenePrimitive::Box(
              at(f, 0.0, rng.Uniform(8.6, 10.0) + 0.15, f.p.y() - 0.5 * height + 0.5),
              {0.5 * lot - 0.2, 0.5 * height + 0.5, 0.15}, f.yaw, Material::kWall,
              static_cast<float>(rng.Uniform(0.35, 0.8)), rng.Seed());
          add(w, 8.0);
        }
        for (double a = -0.5 * lot + rng.Uniform(1.0, 4.0); a < 0.5 * lot;
             a += rng.Uniform(5.0, 9.0)) {
          tree(f, a, rng.Uniform(7.2, 8.2), 6.0);
        }
        if (rng.Chance(0.7)) {
          building(f, rng.Uniform(16.0, 40.0), rng.Uniform(10.0, 20.0), lot * rng.Uniform(0.7, 1.3),
                   rng.Uniform(8.0, 30.0), 8.0);
        }
      } else {
        const int n = static_cast<int>(rng.Uniform(2.0, 7.0));
        for (int k = 0; k < n; ++k) {
          tree(f, rng.Uniform(-0.5 * lot, 0.5 * lot), rng.Uniform(10.0, 45.0), 8.0);
        }
        if (rng.Chance(0.6)) {
          building(f, rng.Uniform(30.0, 70.0), rng.Uniform(10.0, 25.0), rng.Uniform(15.0, 40.0),
                   rng.Uniform(8.0, 40.0), 8.0);
        }
      }
      s += lot + rng.Uniform(0.0, 2.5);
    }
    // Street lamps and parked cars.
    for (double a = rng.Uniform(0.0, 20.0); a < length; a += rng.Uniform(18.0, 35.0)) {
      const Frame f = frame_at(a, side);
      const Eigen::Vector3d p = at(f, 0.0, 6.7, f.p.y());
      add(ScenePrimitive::Cylinder(p.x(), p.z(), p.y() - rng.Uniform(5.5, 8.0), p.y() + 0.5,
                                   rng.Uniform(0.07, 0.12), Material::kMetal,
                                   static_cast<float>(rng.Uniform(0.3, 0.6)), rng.Seed()),
          6.0);
    }
    for (double a = rng.Uniform(0.0, 6.0); a < length; a += 6.0) {
      if (!rng.Chance(options.parked_car_probability)) continue;
      const Frame f = frame_at(a, side);
      const float color = static_cast<float>(rng.Uniform(0.06, 0.85));
      const uint32_t seed = rng.Seed();
      const double len = rng.Uniform(3.8, 4.8);
      ScenePrimitive body =
          ScenePrimitive::Box(at(f, 0.0, 4.95, f.p.y() - 0.45), {0.5 * len, 0.55, 0.9}, f.yaw,
                              Material::kCarBody, color, seed);
      ScenePrimitive cabin =
          ScenePrimitive::Box(at(f, -0.1 * len, 4.95, f.p.y() - 1.25), {0.28 * len, 0.27, 0.8},
                              f.yaw, Material::kCarGlass, color, seed);
      if (clearance.Clear(body, min_clear)) {
        prims.push_back(body);
        prims.push_back(cabin);
      }
    }
  }

  for (int i = 0; i < options.moving_objects; ++i) {
    RoadMover m;
    m.s0 = rng.Uniform(0.0, length);
    m.speed = rng.Uniform(6.0, 12.0);
    m.lateral = -rng.Uniform(2.6, 3.2);
    m.albedo = static_cast<float>(rng.Uniform(0.1, 0.85));
    m.seed = rng.Seed();
    world.movers_.push_back(m);
  }

  GroundSpec spec;
  spec.enabled = true;
  spec.default_y = (T_w_c.front() * Eigen::Vector3d(0.0, options.camera_height, 0.0)).y();
  spec.anchors = points;
  std::vector<Eigen::Vector2d> extra;
  for (const Pose& T : T_w_c) extra.emplace_back(T.translation().x(), T.translation().z());
  world.scene_ = SyntheticScene(std::move(prims), std::move(segments), spec, extra, options.grid);
  return world;
}

std::vector<ScenePrimitive> SyntheticWorld::DynamicPrimitives(double frame) const {
  std::vector<ScenePrimitive> out;
  const double length = road_.length();
  if (length <= 0.0) return out;
  for (const RoadMover& m : movers_) {
    double s = 0.0;
    if (m.s_end > m.s_begin) {
      const double span = m.s_end - m.s_begin;
      s = std::fmod(m.s0 - m.s_begin - m.speed * frame_interval_ * frame, span);
      if (s < 0) s += span;
      s += m.s_begin;
    } else {
      s = std::fmod(m.s0 - m.speed * frame_interval_ * frame, length);
      if (s < 0) s += length;
    }
    const Eigen::Vector3d p = road_.PointAt(s);
    const Eigen::Vector2d t = road_.TangentAt(s);
    const Eigen::Vector2d n(t.y(), -t.x());
    const double yaw = std::atan2(t.y(), t.x());
    const Eigen::Vector3d c(p.x() + m.lateral * n.x(), p.y(), p.z() + m.lateral * n.y());
    if (m.body == RoadMover::Body::kTruck) {
      // A cab at the front (in the direction of travel) and a box trailer behind it.
      const double heading = m.speed > 0.0 ? -1.0 : 1.0;
      const Eigen::Vector3d front = heading * Eigen::Vector3d(t.x(), 0.0, t.y());
      out.push_back(ScenePrimitive::Box(c + 6.9 * front - Eigen::Vector3d(0, 1.5, 0),
                                        {1.1, 1.5, 1.2}, yaw, Material::kCarBody, m.albedo,
                                        m.seed));
      out.push_back(ScenePrimitive::Box(c - 1.2 * front - Eigen::Vector3d(0, 2.35, 0),
                                        {6.6, 1.35, 1.25}, yaw, Material::kWall,
                                        0.35f + 0.5f * m.albedo, m.seed + 1));
      continue;
    }
    out.push_back(ScenePrimitive::Box(c - Eigen::Vector3d(0, 0.5, 0), {2.2, 0.5, 0.9}, yaw,
                                      Material::kCarBody, m.albedo, m.seed));
    out.push_back(ScenePrimitive::Box(
        c - Eigen::Vector3d(0, 1.25, 0) - 0.3 * Eigen::Vector3d(t.x(), 0, t.y()), {1.2, 0.27, 0.8},
        yaw, Material::kCarGlass, m.albedo, m.seed));
  }
  return out;
}

}  // namespace stereovo
