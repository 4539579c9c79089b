#include "synth/world.h"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "core/util/error.h"
#include "synth/path_clearance.h"
#include "synth/procedural_texture.h"
#include "synth/seeded_random.h"

namespace stereovo {

namespace {

// The shortest roadside lot of the street, m.
constexpr double kMinLot = 10.0;

// On a repeating street, the ground within this distance of the road (beyond the roadside's
// first buildings) takes its texture in road coordinates, m.
constexpr double kRepeatedGroundReach = 40.0;

// A primitive's clearance that is not checked (a car's cabin above its checked body).
constexpr double kUnchecked = -1.0;

// The road's frame at arc length s on one side (+1: right of the direction of travel, -1:
// left), in which the roadside is laid out.
struct RoadFrame {
  double s = 0.0;
  int side = 1;
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // ground point on the centre line
  Eigen::Vector2d t = Eigen::Vector2d::Zero();  // tangent
  Eigen::Vector2d n = Eigen::Vector2d::Zero();  // normal towards the side
  double yaw = 0.0;                             // of a box whose u axis is the tangent
};

// Primitives placed together (a tree's trunk and crown, a car's body and cabin) in the frame
// they were laid out in, each with the clearance it keeps from the path: what a repeating street
// lays again one, two, ... periods on.
struct RoadsideGroup {
  struct Part {
    ScenePrimitive primitive;
    double clear = kUnchecked;
  };
  RoadFrame frame;
  std::vector<Part> parts;
};

// `p`, laid out in the road frame `from`, moved to the frame `to`: the same offsets along,
// across and above the road, turned with it. The texture seed and parameters stay.
ScenePrimitive MoveAlongRoad(ScenePrimitive p, const RoadFrame& from, const RoadFrame& to) {
  // The turn from the one tangent to the other, in x-z.
  const double c = from.t.dot(to.t), s = from.t.x() * to.t.y() - from.t.y() * to.t.x();
  const double dx = p.center.x() - from.p.x(), dz = p.center.z() - from.p.z();
  p.center = {to.p.x() + c * dx - s * dz, to.p.y() + (p.center.y() - from.p.y()),
              to.p.z() + s * dx + c * dz};
  if (p.kind == PrimitiveKind::kBox) {
    const double cos_yaw = p.cos_yaw, sin_yaw = p.sin_yaw;
    p.cos_yaw = c * cos_yaw - s * sin_yaw;
    p.sin_yaw = s * cos_yaw + c * sin_yaw;
  }
  return p;
}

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
  if (!(roadside_period == 0.0 ||
        (roadside_period >= kMinRoadsidePeriod && roadside_period < 1e5))) {
    ThrowOptionError(&roadside_period, "must be 0 (off) or within [20, 1e5) m, got " +
                                           std::to_string(roadside_period));
  }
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

  // Roadside objects, lot by lot on each side; on a repeating street, those of the first period.
  SeededRandom rng(HashU64(options.seed, 0x776f726c64ULL));
  PathClearance clearance(road);
  const double min_clear = options.object_clearance;
  const double period = options.roadside_period;
  std::vector<ScenePrimitive> prims;
  std::vector<RoadsideGroup> groups;  // what a repeating street lays again
  // Places a group of primitives laid out in the road frame f when each keeps its clearance
  // from the path (kUnchecked: none), all or none.
  auto place = [&](const RoadFrame& f, std::initializer_list<RoadsideGroup::Part> parts) {
    for (const RoadsideGroup::Part& part : parts) {
      if (part.clear != kUnchecked && !clearance.Clear(part.primitive, part.clear)) return false;
    }
    for (const RoadsideGroup::Part& part : parts) prims.push_back(part.primitive);
    if (period > 0.0) groups.push_back({f, parts});
    return true;
  };
  auto add = [&](const RoadFrame& f, const ScenePrimitive& p, double clear) {
    return place(f, {{p, std::max(clear, min_clear)}});
  };
  auto frame_at = [&](double s, int side) {
    RoadFrame f;
    f.s = s;
    f.side = side;
    f.p = road.PointAt(s);
    f.t = road.TangentAt(s);
    f.n = side * Eigen::Vector2d(f.t.y(), -f.t.x());
    f.yaw = std::atan2(f.t.y(), f.t.x());
    return f;
  };
  auto at = [](const RoadFrame& f, double along, double lateral, double y) {
    return Eigen::Vector3d(f.p.x() + along * f.t.x() + lateral * f.n.x(), y,
                           f.p.z() + along * f.t.y() + lateral * f.n.y());
  };
  auto building = [&](const RoadFrame& f, double setback, double depth, double len, double height,
                      double clear) {
    const float albedo = static_cast<float>(rng.Uniform(0.3, 0.85));
    ScenePrimitive b = ScenePrimitive::Box(
        at(f, 0.0, setback + 0.5 * depth, f.p.y() - 0.5 * height + 1.0),
        {0.5 * len, 0.5 * height + 1.0, 0.5 * depth}, f.yaw, Material::kFacade, albedo, rng.Seed());
    b.param0 = static_cast<float>(rng.Uniform(2.2, 3.8));  // window spacing
    b.param1 = static_cast<float>(rng.Uniform(2.8, 3.5));  // floor height
    return add(f, b, clear);
  };
  auto tree = [&](const RoadFrame& f, double along, double lateral, double clear) {
    const double trunk_h = rng.Uniform(2.0, 3.8);
    const double radius = rng.Uniform(1.3, 3.0);
    const Eigen::Vector3d base = at(f, along, lateral, f.p.y());
    ScenePrimitive canopy = ScenePrimitive::Sphere(
        {base.x(), base.y() - trunk_h - 0.7 * radius, base.z()}, radius, Material::kFoliage,
        static_cast<float>(rng.Uniform(0.25, 0.45)), rng.Seed());
    const ScenePrimitive trunk =
        ScenePrimitive::Cylinder(base.x(), base.z(), base.y() - trunk_h - 0.5 * radius,
                                 base.y() + 0.5, rng.Uniform(0.12, 0.3), Material::kBark,
                                 static_cast<float>(rng.Uniform(0.2, 0.35)), rng.Seed());
    // A second, smaller lobe makes the crown less of a ball.
    const double a = rng.Uniform(0.0, 2.0 * M_PI);
    ScenePrimitive lobe = ScenePrimitive::Sphere(
        canopy.center + radius * Eigen::Vector3d(0.55 * std::cos(a), rng.Uniform(-0.5, 0.1),
                                                 0.55 * std::sin(a)),
        radius * rng.Uniform(0.5, 0.75), Material::kFoliage, canopy.albedo, rng.Seed());
    if (period > 0.0) canopy.param0 = lobe.param0 = 1.0f;  // leaves fixed to the crown
    place(f, {{trunk, clear}, {canopy, min_clear}, {lobe, min_clear}});
  };
  for (int side : {1, -1}) {
    double s = rng.Uniform(0.0, 8.0);
    while (s < length) {
      double lot = rng.Uniform(kMinLot, 26.0);
      if (period > 0.0) {  // the lots of one period end within it, the last one shortened
        if (period - s < kMinLot) break;
        lot = std::min(lot, period - s);
      }
      const RoadFrame f = frame_at(s + 0.5 * lot, side);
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
          add(f, w, 8.0);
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
    // Street lamps and parked cars (on a repeating street, the last ones of a period as far
    // from the next period's first as the smallest spacing).
    auto more = [&](double a, double spacing) {
      return a < length && (period <= 0.0 || a <= period - spacing);
    };
    for (double a = rng.Uniform(0.0, 20.0); more(a, 18.0); a += rng.Uniform(18.0, 35.0)) {
      const RoadFrame f = frame_at(a, side);
      const Eigen::Vector3d p = at(f, 0.0, 6.7, f.p.y());
      add(f,
          ScenePrimitive::Cylinder(p.x(), p.z(), p.y() - rng.Uniform(5.5, 8.0), p.y() + 0.5,
                                   rng.Uniform(0.07, 0.12), Material::kMetal,
                                   static_cast<float>(rng.Uniform(0.3, 0.6)), rng.Seed()),
          6.0);
    }
    for (double a = rng.Uniform(0.0, 6.0); more(a, 6.0); a += 6.0) {
      if (!rng.Chance(options.parked_car_probability)) continue;
      const RoadFrame f = frame_at(a, side);
      const float color = static_cast<float>(rng.Uniform(0.06, 0.85));
      const uint32_t seed = rng.Seed();
      const double len = rng.Uniform(3.8, 4.8);
      ScenePrimitive body =
          ScenePrimitive::Box(at(f, 0.0, 4.95, f.p.y() - 0.45), {0.5 * len, 0.55, 0.9}, f.yaw,
                              Material::kCarBody, color, seed);
      ScenePrimitive cabin =
          ScenePrimitive::Box(at(f, -0.1 * len, 4.95, f.p.y() - 1.25), {0.28 * len, 0.27, 0.8},
                              f.yaw, Material::kCarGlass, color, seed);
      place(f, {{body, min_clear}, {cabin, kUnchecked}});
    }
  }
  // The later periods: every group again in the road frame one, two, ... periods on.
  for (int k = 1; period > 0.0 && k * period < length; ++k) {
    for (const RoadsideGroup& g : groups) {
      if (g.frame.s + k * period >= length) continue;
      const RoadFrame to = frame_at(g.frame.s + k * period, g.frame.side);
      std::vector<ScenePrimitive> moved;
      bool clear = true;
      for (const RoadsideGroup::Part& part : g.parts) {
        moved.push_back(MoveAlongRoad(part.primitive, g.frame, to));
        clear = clear && (part.clear == kUnchecked || clearance.Clear(moved.back(), part.clear));
      }
      if (clear) prims.insert(prims.end(), moved.begin(), moved.end());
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
  SceneGridOptions grid = options.grid;
  if (period > 0.0) {
    // The ground repeats where the road is listed: out to where little of it is seen.
    spec.texture_period = period;
    grid.road_reach = std::max(grid.road_reach, kRepeatedGroundReach);
  }
  std::vector<Eigen::Vector2d> extra;
  for (const Pose& T : T_w_c) extra.emplace_back(T.translation().x(), T.translation().z());
  world.scene_ = SyntheticScene(std::move(prims), std::move(segments), spec, extra, grid);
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
