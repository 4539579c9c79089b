#pragma once

#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/geometry/se3.h"
#include "synth/scene.h"

namespace stereovo {

// Layout of the synthetic street around a camera path: the road under the path (and beyond
// both of its ends), building facades, walls, trees, poles and parked cars beside it, and a
// few cars driving on it. All of it is drawn from the seed; nothing is random at render time.
struct SyntheticWorldOptions {
  uint64_t seed = 1;
  double camera_height = 1.65;          // metres above the road
  int moving_objects = 2;               // cars driving on the road
  double road_extension = 120.0;        // road continues this far beyond the path's ends
  double object_clearance = 4.0;        // nothing static closer than this to any part of the path
  double building_probability = 0.6;    // share of the roadside lots with a building
  double parked_car_probability = 0.3;  // per 6 m parking slot
  // > 0: the roadside repeats every this many metres of road (arc length): the buildings,
  // walls, trees, lamps and parked cars of the first period, with their texture seeds, are laid
  // again in the road's frame at s + period, s + 2 period, ..., and the ground near the road
  // takes its texture in road coordinates modulo the period, so that places one period apart
  // look alike (look-alike places for the loop closer). 0: off; else >= kMinRoadsidePeriod.
  double roadside_period = 0.0;
  static constexpr double kMinRoadsidePeriod = 20.0;  // a lot (>= 10 m) after the first offset
  SceneGridOptions grid;
  double frame_interval = 0.1;  // s from one frame to the next, for the moving cars
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// Road layout across the centre line (lateral offsets in metres, both sides alike).
struct RoadProfile {
  static constexpr double kLaneLine = 1.8;  // dashed lines at +-1.8
  static constexpr double kEdgeLine = 3.6;  // solid lines
  static constexpr double kCurb = 6.0;      // end of the parking strip
  static constexpr double kSidewalk = 6.3;  // start of the sidewalk
  static constexpr double kSidewalkEnd = 9.0;
};

// A polyline of ground points with arc length.
class RoadPath {
 public:
  RoadPath() = default;
  explicit RoadPath(std::vector<Eigen::Vector3d> points);
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  Eigen::Vector3d PointAt(double s) const;    // clamped to the ends
  Eigen::Vector2d TangentAt(double s) const;  // unit, in (x, z)
  const std::vector<Eigen::Vector3d>& points() const { return points_; }
  const std::vector<double>& arc() const { return arc_; }

 private:
  size_t SegmentAt(double s) const;
  std::vector<Eigen::Vector3d> points_;
  std::vector<double> arc_;
};

// The road under a camera path (T_world_camera of every frame): the ground points
// `camera_height` below the cameras, at least 2 m apart, and the road continued straight for
// `extension` metres beyond both ends (stopping short of other parts of the path). Throws
// InputError for an empty path.
std::vector<Eigen::Vector3d> RoadPointsAlongPath(const std::vector<Pose>& T_w_c,
                                                 double camera_height, double extension);

// The road's centre line as scene segments (for the markings), one per pair of points.
std::vector<RoadSegment> CentreLineSegments(const RoadPath& road);

// A vehicle driving along the road at a fixed offset from its centre line; its boxes are built
// for the time of each frame.
struct RoadMover {
  enum class Body : uint8_t { kCar, kTruck };
  double s0 = 0.0;       // arc length at frame 0
  double speed = 0.0;    // m/s along -s (oncoming); negative: along +s
  double lateral = 0.0;  // m, positive to the right of the road's direction
  float albedo = 0.5f;
  uint32_t seed = 0;
  Body body = Body::kCar;
  // Drives within [s_begin, s_end) of the road, wrapping there; s_end <= s_begin: the whole road.
  double s_begin = 0.0, s_end = 0.0;
};

class SyntheticWorld {
 public:
  SyntheticWorld() = default;

  // The street world around the camera path (T_world_camera of every frame, world = first
  // camera). Throws InputError for bad options or an empty path.
  static SyntheticWorld AlongPath(const std::vector<Pose>& T_w_c,
                                  const SyntheticWorldOptions& options);

  // A world made of the given primitives only (tests, the courtyard); the ground is optional.
  static SyntheticWorld FromPrimitives(std::vector<ScenePrimitive> primitives,
                                       const GroundSpec& ground, uint64_t seed,
                                       const SceneGridOptions& grid = {});

  // A world assembled elsewhere (the highway): its scene, the road the movers drive on, and
  // the movers with the time between frames.
  static SyntheticWorld FromParts(SyntheticScene scene, RoadPath road,
                                  std::vector<RoadMover> movers, double frame_interval,
                                  uint64_t seed);

  const SyntheticScene& scene() const { return scene_; }
  const RoadPath& road() const { return road_; }
  uint64_t seed() const { return seed_; }
  double frame_interval() const { return frame_interval_; }

  // The moving vehicles (boxes) at the time of frame `frame` (frame_interval() apart; between
  // two frames' times for a fractional `frame`).
  std::vector<ScenePrimitive> DynamicPrimitives(double frame) const;

 private:
  SyntheticScene scene_;
  RoadPath road_;
  std::vector<RoadMover> movers_;
  double frame_interval_ = 0.1;
  uint64_t seed_ = 1;
};

}  // namespace stereovo
