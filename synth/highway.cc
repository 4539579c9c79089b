#include "synth/highway.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/util/error.h"
#include "synth/path_clearance.h"
#include "synth/procedural_texture.h"
#include "synth/seeded_random.h"

namespace stereovo {

namespace {

// Nothing of the road's furniture stands closer than this to the camera path (m).
constexpr double kFurnitureClearance = 2.0;
// Trees and buildings keep this far from the path (m).
constexpr double kTreeClearance = 28.0;
constexpr double kBuildingClearance = 60.0;
// The hills start this far from the path and reach their full height this much further out.
constexpr double kReliefStart = 45.0;
constexpr double kReliefRise = 140.0;
constexpr double kHillHeight = 40.0;
// Objects stand at most this far from the road's bounding box (the ground's extent is fixed
// by it, see HighwayWorld).
constexpr double kObjectReach = 320.0;
// The road continues this far beyond both ends of the path (m): far enough that its end is
// not seen from the path.
constexpr double kRoadExtension = 400.0;

double Smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3.0 - 2.0 * x);
}

size_t SegmentIndex(const RoadPath& road, double s) {
  const std::vector<double>& arc = road.arc();
  if (arc.size() < 2) return 0;
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  const size_t i = it == arc.begin() ? 0 : static_cast<size_t>(it - arc.begin()) - 1;
  return std::min(i, arc.size() - 2);
}

// The profile of every segment of the road: ramp where the path turns by more than 40 m /
// ramp_radius over 40 m of arc length; ramps shorter than 30 m are dropped, carriageways
// shorter than 150 m between two ramps joined to them.
std::vector<uint8_t> SegmentProfiles(const RoadPath& road, double ramp_radius) {
  const size_t n = road.points().size() < 2 ? 0 : road.points().size() - 1;
  std::vector<uint8_t> profile(n, HighwayProfile::kCarriageway);
  constexpr double kHalfSpan = 20.0;
  for (size_t i = 0; i < n; ++i) {
    const double s = 0.5 * (road.arc()[i] + road.arc()[i + 1]);
    const Eigen::Vector2d a = road.TangentAt(s - kHalfSpan), b = road.TangentAt(s + kHalfSpan);
    const double turn = std::abs(std::atan2(a.x() * b.y() - a.y() * b.x(), a.dot(b)));
    if (turn > 2.0 * kHalfSpan / ramp_radius) profile[i] = HighwayProfile::kRamp;
  }
  auto fill_runs = [&](uint8_t kind, double min_length, bool inner_only) {
    size_t i = 0;
    while (i < n) {
      size_t j = i;
      while (j < n && profile[j] == profile[i]) ++j;
      const double length = road.arc()[j] - road.arc()[i];
      const bool inner = i > 0 && j < n;
      if (profile[i] == kind && length < min_length && (inner || !inner_only)) {
        std::fill(
            profile.begin() + static_cast<long>(i), profile.begin() + static_cast<long>(j),
            kind == HighwayProfile::kRamp ? HighwayProfile::kCarriageway : HighwayProfile::kRamp);
      }
      i = j;
    }
  };
  fill_runs(HighwayProfile::kRamp, 30.0, false);
  fill_runs(HighwayProfile::kCarriageway, 150.0, true);
  return profile;
}

// A place beside the road: the centre line's point, its direction and the normal to the right.
struct RoadFrame {
  Eigen::Vector3d p;
  Eigen::Vector2d t, n;
  double yaw;
  Eigen::Vector3d At(double along, double lateral, double y) const {
    return {p.x() + along * t.x() + lateral * n.x(), y, p.z() + along * t.y() + lateral * n.y()};
  }
};

RoadFrame FrameAt(const RoadPath& road, double s) {
  RoadFrame f;
  f.p = road.PointAt(s);
  f.t = road.TangentAt(s);
  f.n = Eigen::Vector2d(f.t.y(), -f.t.x());
  f.yaw = std::atan2(f.t.y(), f.t.x());
  return f;
}

// Places the primitives of the highway.
class HighwayBuilder {
 public:
  HighwayBuilder(const RoadPath& road, const std::vector<uint8_t>& profiles,
                 const HighwayProfile& profile, const SyntheticScene& terrain,
                 const Eigen::Vector4d& bounds, uint64_t seed)
      : road_(road),
        profiles_(profiles),
        hp_(profile),
        terrain_(terrain),
        bounds_(bounds),
        clearance_(road),
        rng_(HashU64(seed, 0x68696768ULL)) {}

  std::vector<ScenePrimitive> Build() {
    GuardRails();
    ReflectorPosts();
    Gantries();
    RoadsideSigns();
    TreeLines();
    Copses();
    Farms();
    return std::move(prims_);
  }

 private:
  uint8_t ProfileAt(double s) const {
    return profiles_.empty() ? HighwayProfile::kCarriageway : profiles_[SegmentIndex(road_, s)];
  }
  bool CarriagewayAround(double s, double half) const {
    for (double a = s - half; a <= s + half; a += 5.0) {
      if (ProfileAt(a) != HighwayProfile::kCarriageway) return false;
    }
    return true;
  }
  Eigen::Vector3d Offset(double s, double lateral) const {
    return FrameAt(road_, s).At(0.0, lateral, road_.PointAt(s).y());
  }
  bool Inside(const ScenePrimitive& p) const {
    const Eigen::Vector4d b = p.FootprintBounds();
    return b[0] >= bounds_[0] && b[1] >= bounds_[1] && b[2] <= bounds_[2] && b[3] <= bounds_[3];
  }
  bool Add(const ScenePrimitive& p, double clearance) {
    if (!Inside(p) || !clearance_.Clear(p, clearance)) return false;
    prims_.push_back(p);
    return true;
  }
  // Adds all of the group or nothing.
  bool AddGroup(const std::vector<ScenePrimitive>& group, double clearance) {
    for (const ScenePrimitive& p : group) {
      if (!Inside(p) || !clearance_.Clear(p, clearance)) return false;
    }
    prims_.insert(prims_.end(), group.begin(), group.end());
    return true;
  }
  // True when no part of the road farther than `arc_margin` (in arc length) from s comes
  // within `distance` of (x, z): for what spans the carriageway overhead.
  bool AloneOverRoad(double s, const Eigen::Vector3d& c, double arc_margin, double distance) const {
    const auto& pts = road_.points();
    for (size_t i = 0; i < pts.size(); ++i) {
      if (std::abs(road_.arc()[i] - s) <= arc_margin) continue;
      if (Eigen::Vector2d(pts[i].x() - c.x(), pts[i].z() - c.z()).norm() < distance) return false;
    }
    return true;
  }

  // W-beam guard rails on posts: pieces of 8 m as chords of the offset curve.
  void GuardRails() {
    constexpr double kPiece = 8.0;
    for (double s = 0.0; s + kPiece <= road_.length(); s += kPiece) {
      std::vector<std::pair<double, double>> rails;  // lateral, side the posts stand on
      if (ProfileAt(s + 0.5 * kPiece) == HighwayProfile::kRamp) {
        rails = {{hp_.ramp_right_rail, 1.0}, {hp_.ramp_left_rail, -1.0}};
      } else {
        rails = {{hp_.right_rail, 1.0},
                 {hp_.median + 0.3, -1.0},
                 {hp_.median - 0.3, 1.0},
                 {hp_.opposite_rail, -1.0}};
      }
      for (const auto& [lateral, outward] : rails) {
        const Eigen::Vector3d a = Offset(s, lateral), b = Offset(s + kPiece, lateral);
        const Eigen::Vector3d mid = 0.5 * (a + b);
        const double chord = Eigen::Vector2d(b.x() - a.x(), b.z() - a.z()).norm();
        const double yaw = std::atan2(b.z() - a.z(), b.x() - a.x());
        Add(ScenePrimitive::Box(mid - Eigen::Vector3d(0.0, 0.6, 0.0),
                                {0.5 * chord + 0.03, 0.15, 0.05}, yaw, Material::kMetal, 0.62f,
                                rng_.Seed()),
            kFurnitureClearance);
        for (double along : {0.0, 0.5 * kPiece}) {
          const Eigen::Vector3d q = Offset(s + along, lateral + outward * 0.12);
          Add(ScenePrimitive::Box(q - Eigen::Vector3d(0.0, 0.25, 0.0), {0.05, 0.5, 0.07}, yaw,
                                  Material::kMetal, 0.4f, rng_.Seed()),
              kFurnitureClearance);
        }
      }
    }
  }

  // White reflector posts with a black band every 50 m on both outer edges.
  void ReflectorPosts() {
    for (double s = rng_.Uniform(0.0, 50.0); s < road_.length(); s += 50.0) {
      const bool ramp = ProfileAt(s) == HighwayProfile::kRamp;
      for (double lateral : {ramp ? hp_.ramp_right_rail - 0.45 : hp_.right_edge + 2.5,
                             ramp ? hp_.ramp_left_rail + 0.45 : hp_.opposite_outer - 2.5}) {
        const RoadFrame f = FrameAt(road_, s);
        const Eigen::Vector3d base = f.At(0.0, lateral, f.p.y());
        AddGroup({ScenePrimitive::Box(base - Eigen::Vector3d(0.0, 0.45, 0.0), {0.06, 0.55, 0.06},
                                      f.yaw, Material::kMetal, 0.85f, rng_.Seed()),
                  ScenePrimitive::Box(base - Eigen::Vector3d(0.0, 0.82, 0.0), {0.065, 0.1, 0.065},
                                      f.yaw, Material::kMetal, 0.07f, rng_.Seed())},
                 kFurnitureClearance);
      }
    }
  }

  // Sign boards hung from a beam on two posts over a carriageway; those over the opposite one
  // show the cameras their backs.
  void Gantry(double s, bool opposite) {
    const RoadFrame f = FrameAt(road_, s);
    const double gy = f.p.y();
    const double outer = opposite ? hp_.opposite_rail - 1.0 : hp_.right_rail + 1.0;
    const double inner = hp_.median;
    const double centre = 0.5 * (outer + inner), span = std::abs(outer - inner);
    constexpr double kTop = 7.4;  // m above the road
    std::vector<ScenePrimitive> posts;
    for (double lateral : {outer, inner}) {
      posts.push_back(ScenePrimitive::Box(f.At(0.0, lateral, gy - 0.5 * kTop + 0.5),
                                          {0.25, 0.5 * kTop + 0.5, 0.25}, f.yaw, Material::kMetal,
                                          0.5f, rng_.Seed()));
    }
    if (!AddGroup(posts, kFurnitureClearance)) return;
    prims_.push_back(ScenePrimitive::Box(f.At(0.0, centre, gy - kTop + 0.35),
                                         {0.25, 0.35, 0.5 * span + 0.25}, f.yaw, Material::kMetal,
                                         0.5f, rng_.Seed()));
    const int boards = 1 + static_cast<int>(rng_.Uniform(0.0, 2.999));
    const double edge_a = opposite ? hp_.opposite_inner : hp_.left_edge;
    const double edge_b = opposite ? hp_.opposite_outer : hp_.right_edge;
    const double slot = (edge_b - edge_a) / boards;
    for (int k = 0; k < boards; ++k) {
      const double half_w = std::min(0.5 * std::abs(slot) * 0.85, 3.0);
      const double half_h = rng_.Uniform(1.2, 1.7);
      const double lateral = edge_a + (k + 0.5) * slot;
      const double along = opposite ? 0.4 : -0.4;  // on the side facing its traffic
      const double yaw = opposite ? f.yaw + M_PI : f.yaw;
      const float colour = static_cast<float>(rng_.Chance(0.6) ? rng_.Uniform(0.16, 0.24)
                                                               : rng_.Uniform(0.26, 0.34));
      prims_.push_back(ScenePrimitive::Box(f.At(along, lateral, gy - kTop + 0.1 + half_h),
                                           {0.08, half_h, half_w}, yaw, Material::kSign, colour,
                                           rng_.Seed()));
    }
  }

  void Gantries() {
    for (double s = rng_.Uniform(150.0, 600.0); s < road_.length();
         s += rng_.Uniform(600.0, 1400.0)) {
      if (!CarriagewayAround(s, 40.0)) continue;
      const Eigen::Vector3d c = Offset(s, hp_.median);
      if (!AloneOverRoad(s, c, 80.0, 60.0)) continue;
      Gantry(s, false);
      if (rng_.Chance(0.5)) Gantry(s + rng_.Uniform(15.0, 60.0), true);
    }
  }

  // Boards on two posts beyond the outer guard rails.
  void RoadsideSigns() {
    for (double s = rng_.Uniform(100.0, 400.0); s < road_.length();
         s += rng_.Uniform(250.0, 600.0)) {
      const bool opposite = rng_.Chance(0.4);
      const bool ramp = ProfileAt(s) == HighwayProfile::kRamp;
      if (ramp && opposite) continue;
      const double rail =
          opposite ? hp_.opposite_rail : (ramp ? hp_.ramp_right_rail : hp_.right_rail);
      const double half_w = rng_.Uniform(1.0, 1.9), half_h = rng_.Uniform(0.7, 1.3);
      const double lateral = rail + (opposite ? -1.0 : 1.0) * (rng_.Uniform(2.0, 4.0) + half_w);
      const RoadFrame f = FrameAt(road_, s);
      const double gy = f.p.y();
      const double bottom = gy - rng_.Uniform(1.5, 2.2);
      const double yaw = opposite ? f.yaw + M_PI : f.yaw;
      const float colour = static_cast<float>(rng_.Uniform(0.14, 0.32));
      std::vector<ScenePrimitive> sign = {
          ScenePrimitive::Box(f.At(0.0, lateral, bottom - half_h), {0.07, half_h, half_w}, yaw,
                              Material::kSign, colour, rng_.Seed())};
      for (double side : {-1.0, 1.0}) {
        const Eigen::Vector3d q = f.At(0.1, lateral + side * (half_w - 0.35), gy);
        sign.push_back(ScenePrimitive::Cylinder(q.x(), q.z(), bottom - half_h, gy + 0.5, 0.06,
                                                Material::kMetal, 0.45f, rng_.Seed()));
      }
      AddGroup(sign, kFurnitureClearance);
    }
  }

  // A tree standing on the terrain at (x, z); `scale` sizes it.
  bool Tree(double x, double z, double scale) {
    const double base = terrain_.GroundY(x, z);
    const double trunk_h = scale * rng_.Uniform(2.5, 4.5);
    const double radius = scale * rng_.Uniform(2.2, 4.0);
    const ScenePrimitive canopy =
        ScenePrimitive::Sphere({x, base - trunk_h - 0.7 * radius, z}, radius, Material::kFoliage,
                               static_cast<float>(rng_.Uniform(0.22, 0.42)), rng_.Seed());
    const ScenePrimitive trunk = ScenePrimitive::Cylinder(
        x, z, base - trunk_h - 0.5 * radius, base + 1.0, scale * rng_.Uniform(0.18, 0.35),
        Material::kBark, static_cast<float>(rng_.Uniform(0.2, 0.35)), rng_.Seed());
    const double a = rng_.Uniform(0.0, 2.0 * M_PI);
    const ScenePrimitive lobe = ScenePrimitive::Sphere(
        canopy.center + radius * Eigen::Vector3d(0.55 * std::cos(a), rng_.Uniform(-0.5, 0.1),
                                                 0.55 * std::sin(a)),
        radius * rng_.Uniform(0.5, 0.75), Material::kFoliage, canopy.albedo, rng_.Seed());
    return AddGroup({trunk, canopy, lobe}, kTreeClearance);
  }

  // Rows of trees along the road, 30-90 m out, with gaps between them.
  void TreeLines() {
    for (double side : {1.0, -1.0}) {
      const double start = side > 0 ? 30.0 : -hp_.opposite_rail + 8.0;
      for (double s = rng_.Uniform(0.0, 150.0); s < road_.length();) {
        const double run = rng_.Uniform(40.0, 300.0);
        const double lateral = start + rng_.Uniform(0.0, 35.0);
        const int rows = rng_.Chance(0.4) ? 2 : 1;
        for (double a = s; a < std::min(s + run, road_.length()); a += rng_.Uniform(5.0, 9.0)) {
          const RoadFrame f = FrameAt(road_, a);
          for (int r = 0; r < rows; ++r) {
            const Eigen::Vector3d q =
                f.At(0.0, side * (lateral + 6.5 * r + rng_.Uniform(-2.0, 2.0)), 0.0);
            Tree(q.x(), q.z(), rng_.Uniform(0.85, 1.3));
          }
        }
        s += run + rng_.Uniform(30.0, 200.0);
      }
    }
  }

  // Clumps of trees on the fields and hills, 80-300 m out.
  void Copses() {
    for (double s = rng_.Uniform(0.0, 60.0); s < road_.length(); s += rng_.Uniform(50.0, 140.0)) {
      const RoadFrame f = FrameAt(road_, s);
      const double side = rng_.Chance(0.5) ? 1.0 : -1.0;
      const Eigen::Vector3d c =
          f.At(rng_.Uniform(-30.0, 30.0), side * rng_.Uniform(80.0, 300.0), 0.0);
      const int trees = static_cast<int>(rng_.Uniform(4.0, 14.0));
      for (int k = 0; k < trees; ++k) {
        const double a = rng_.Uniform(0.0, 2.0 * M_PI),
                     r = 20.0 * std::sqrt(rng_.Uniform(0.0, 1.0));
        Tree(c.x() + r * std::cos(a), c.z() + r * std::sin(a), rng_.Uniform(0.9, 1.5));
      }
    }
  }

  // A farmhouse and a barn now and then, 70-280 m out.
  void Farms() {
    for (double s = rng_.Uniform(100.0, 500.0); s < road_.length();
         s += rng_.Uniform(250.0, 700.0)) {
      const RoadFrame f = FrameAt(road_, s);
      const double side = rng_.Chance(0.5) ? 1.0 : -1.0;
      const double lateral = side * rng_.Uniform(70.0, 280.0);
      const double yaw = f.yaw + rng_.Uniform(-0.6, 0.6);
      const Eigen::Vector3d house = f.At(0.0, lateral, 0.0);
      const double base = terrain_.GroundY(house.x(), house.z());
      const double h = rng_.Uniform(6.0, 10.0);
      ScenePrimitive b = ScenePrimitive::Box(
          {house.x(), base - 0.5 * h + 1.0, house.z()},
          {rng_.Uniform(4.0, 7.0), 0.5 * h + 1.0, rng_.Uniform(4.0, 6.0)}, yaw, Material::kFacade,
          static_cast<float>(rng_.Uniform(0.45, 0.8)), rng_.Seed());
      b.param0 = static_cast<float>(rng_.Uniform(2.4, 3.6));
      b.param1 = static_cast<float>(rng_.Uniform(2.8, 3.3));
      if (!Add(b, kBuildingClearance)) continue;
      const Eigen::Vector3d barn =
          f.At(rng_.Uniform(18.0, 30.0), lateral + side * rng_.Uniform(-8.0, 12.0), 0.0);
      const double barn_base = terrain_.GroundY(barn.x(), barn.z());
      const double bh = rng_.Uniform(7.0, 12.0);
      Add(ScenePrimitive::Box({barn.x(), barn_base - 0.5 * bh + 1.0, barn.z()},
                              {rng_.Uniform(8.0, 15.0), 0.5 * bh + 1.0, rng_.Uniform(5.0, 8.0)},
                              yaw, Material::kWall, static_cast<float>(rng_.Uniform(0.3, 0.6)),
                              rng_.Seed()),
          kBuildingClearance);
    }
  }

  const RoadPath& road_;
  const std::vector<uint8_t>& profiles_;
  const HighwayProfile& hp_;
  const SyntheticScene& terrain_;
  Eigen::Vector4d bounds_;
  PathClearance clearance_;
  SeededRandom rng_;
  std::vector<ScenePrimitive> prims_;
};

// Traffic on the carriageway stretches of the road: in the own direction on the lanes beside
// the camera's, and oncoming; trucks keep to the outer lanes.
std::vector<RoadMover> Traffic(const RoadPath& road, const std::vector<uint8_t>& profiles,
                               const HighwayProfile& hp, double per_km, uint64_t seed) {
  SeededRandom rng(HashU64(seed, 0x74726166ULL));
  std::vector<RoadMover> movers;
  size_t i = 0;
  while (i < profiles.size()) {
    size_t j = i;
    while (j < profiles.size() && profiles[j] == profiles[i]) ++j;
    const double s_begin = road.arc()[i], s_end = road.arc()[j];
    if (profiles[i] == HighwayProfile::kCarriageway && s_end - s_begin > 200.0) {
      const int count = static_cast<int>(std::lround(per_km * (s_end - s_begin) / 1000.0));
      for (int direction = 0; direction < 2; ++direction) {
        for (int k = 0; k < count; ++k) {
          RoadMover m;
          m.s_begin = s_begin;
          m.s_end = s_end;
          m.s0 = rng.Uniform(s_begin, s_end);
          m.albedo = static_cast<float>(rng.Uniform(0.08, 0.85));
          m.seed = rng.Seed();
          const bool truck = rng.Chance(0.2);
          m.body = truck ? RoadMover::Body::kTruck : RoadMover::Body::kCar;
          const double speed = truck ? rng.Uniform(22.0, 25.0) : rng.Uniform(24.0, 36.0);
          if (direction == 0) {  // with the camera, on a lane beside its own
            int lane = truck ? 0 : static_cast<int>(rng.Uniform(0.0, hp.lanes - 1.001));
            if (lane >= hp.camera_lane) lane = truck ? hp.camera_lane + 1 : lane + 1;
            m.lateral = hp.OwnLane(lane);
            m.speed = -speed;
          } else {
            const int lane = truck ? 0 : static_cast<int>(rng.Uniform(0.0, hp.lanes - 0.001));
            m.lateral = hp.OppositeLane(lane);
            m.speed = speed;
          }
          movers.push_back(m);
        }
      }
    }
    i = j;
  }
  return movers;
}

}  // namespace

void HighwayOptions::Validate() const {
  if (lanes < 2 || lanes > 5) {
    ThrowOptionError(&lanes, "must be within [2, 5], got " + std::to_string(lanes));
  }
  if (!(traffic_per_km >= 0.0 && traffic_per_km <= 60.0)) {
    ThrowOptionError(&traffic_per_km,
                     "must be within [0, 60], got " + std::to_string(traffic_per_km));
  }
  if (!(lane_width >= 2.5 && lane_width <= 5.0)) {
    ThrowOptionError(&lane_width, "must be within [2.5, 5] m");
  }
  if (!(ramp_radius > 0.0 && ramp_radius < 1e4)) {
    ThrowOptionError(&ramp_radius, "must be within (0, 1e4) m");
  }
}

HighwayProfile::HighwayProfile(const HighwayOptions& o)
    : lanes(o.lanes), camera_lane((o.lanes - 1) / 2), lane_width(o.lane_width) {
  const double w = lane_width;
  right_edge = (camera_lane + 0.5) * w;
  left_edge = -(lanes - camera_lane - 0.5) * w;
  median = left_edge - 2.5;
  opposite_inner = left_edge - 5.0;
  opposite_outer = opposite_inner - lanes * w;
  right_rail = right_edge + 3.1;
  opposite_rail = opposite_outer - 3.1;
  ramp_right_rail = 0.5 * w + 1.8;
  ramp_left_rail = -(0.5 * w + 1.3);
}

double HighwayProfile::OwnLane(int k) const { return right_edge - (k + 0.5) * lane_width; }

double HighwayProfile::OppositeLane(int k) const { return opposite_outer + (k + 0.5) * lane_width; }

std::vector<RoadCrossSection> HighwayProfile::CrossSections() const {
  const double w = lane_width;
  constexpr double kDash = 18.0, kDashDuty = 6.0 / 18.0;
  RoadCrossSection road;
  road.bands = {{opposite_rail - 8.0, opposite_outer - 2.75, GroundCover::kGrass},
                {opposite_outer - 2.75, left_edge - 4.0, GroundCover::kAsphalt},
                {left_edge - 4.0, left_edge - 1.0, GroundCover::kGrass},
                {left_edge - 1.0, right_edge + 2.75, GroundCover::kAsphalt},
                {right_edge + 2.75, right_rail + 14.0, GroundCover::kGrass}};
  road.lines = {{right_edge, 0.25, 1.0, 1.0},
                {left_edge, 0.15, 1.0, 1.0},
                {opposite_inner, 0.15, 1.0, 1.0},
                {opposite_outer, 0.25, 1.0, 1.0}};
  for (int k = 1; k < lanes; ++k) {
    road.lines.push_back({right_edge - k * w, 0.15, kDash, kDashDuty});
    road.lines.push_back({opposite_inner - k * w, 0.15, kDash, kDashDuty});
  }
  RoadCrossSection ramp;
  ramp.bands = {{ramp_left_rail - 12.0, -0.5 * w - 1.0, GroundCover::kGrass},
                {-0.5 * w - 1.0, 0.5 * w + 1.5, GroundCover::kAsphalt},
                {0.5 * w + 1.5, ramp_right_rail + 12.0, GroundCover::kGrass}};
  ramp.lines = {{0.5 * w, 0.25, 1.0, 1.0}, {-0.5 * w, 0.2, 1.0, 1.0}};
  std::vector<RoadCrossSection> out(2);
  out[kCarriageway] = road;
  out[kRamp] = ramp;
  return out;
}

SyntheticWorld HighwayWorld(const std::vector<Pose>& T_w_c, const SyntheticWorldOptions& world,
                            const HighwayOptions& options) {
  world.Validate();
  options.Validate();
  const std::vector<Eigen::Vector3d> points =
      RoadPointsAlongPath(T_w_c, world.camera_height, kRoadExtension);
  RoadPath road(points);
  const std::vector<uint8_t> profiles = SegmentProfiles(road, options.ramp_radius);
  std::vector<RoadSegment> segments = CentreLineSegments(road);
  for (size_t i = 0; i < segments.size(); ++i) segments[i].profile = profiles[i];
  const HighwayProfile hp(options);

  // Hills: smooth noise of a few hundred metres, rising from kReliefStart off the path.
  const PathClearance path(road);
  const uint32_t hill_seed = static_cast<uint32_t>(HashU64(world.seed, 0x68696c6cULL));
  GroundSpec ground;
  ground.enabled = true;
  ground.default_y = (T_w_c.front() * Eigen::Vector3d(0.0, world.camera_height, 0.0)).y();
  ground.anchors = points;
  ground.cross_sections = hp.CrossSections();
  ground.relief = [&path, hill_seed](double x, double z) {
    const double d = path.DistanceTo({x, z}, kReliefStart + kReliefRise);
    const double rise = Smoothstep((d - kReliefStart) / kReliefRise);
    if (rise <= 0.0) return 0.0;
    const double n = 0.5 + 0.55 * ValueNoise2(x / 420.0, z / 420.0, hill_seed) +
                     0.25 * ValueNoise2(x / 150.0, z / 150.0, hill_seed + 1) +
                     0.08 * ValueNoise2(x / 55.0, z / 55.0, hill_seed + 2);
    return rise * kHillHeight * std::pow(std::clamp(n, 0.0, 1.0), 1.5);
  };

  // The grid covers the road's bounding box widened by kObjectReach (and the margin beyond),
  // whatever stands in it: the terrain of a scene without primitives is the final one, and the
  // trees and buildings are set on it.
  double min_x = 1e300, min_z = 1e300, max_x = -1e300, max_z = -1e300;
  for (const Eigen::Vector3d& p : points) {
    min_x = std::min(min_x, p.x());
    max_x = std::max(max_x, p.x());
    min_z = std::min(min_z, p.z());
    max_z = std::max(max_z, p.z());
  }
  const Eigen::Vector4d bounds(min_x - kObjectReach, min_z - kObjectReach, max_x + kObjectReach,
                               max_z + kObjectReach);
  std::vector<Eigen::Vector2d> extra = {{bounds[0], bounds[1]}, {bounds[2], bounds[3]}};
  for (const Pose& T : T_w_c) extra.emplace_back(T.translation().x(), T.translation().z());
  SceneGridOptions grid = world.grid;
  grid.margin = 120.0;
  double reach = 0.0;
  for (const RoadCrossSection& c : ground.cross_sections) {
    for (const RoadBand& b : c.bands) {
      reach = std::max({reach, std::abs(b.lateral_lo), std::abs(b.lateral_hi)});
    }
  }
  grid.road_reach = reach + 1.0;

  const SyntheticScene terrain({}, {}, ground, extra, grid);
  std::vector<ScenePrimitive> prims =
      HighwayBuilder(road, profiles, hp, terrain, bounds, world.seed).Build();
  std::vector<RoadMover> movers = Traffic(road, profiles, hp, options.traffic_per_km, world.seed);
  SyntheticScene scene(std::move(prims), std::move(segments), ground, extra, grid);
  return SyntheticWorld::FromParts(std::move(scene), std::move(road), std::move(movers),
                                   world.frame_interval, world.seed);
}

}  // namespace stereovo
