#pragma once

#include <vector>

#include "core/geometry/se3.h"
#include "synth/scene.h"
#include "synth/world.h"

namespace stereovo {

// A highway along a camera path, a stand-in for fast driving where most of what the cameras
// see is far away (KITTI 01): two carriageways of `lanes` lanes with dashed lane lines and solid
// edge lines, guard rails on both edges and in the median, reflector posts every 50 m, a sign
// gantry or a roadside sign board now and then, tree lines, copses and a few farm buildings
// 30-300 m off the road, hills rising from 45 m out, and traffic in both directions at highway
// speeds. Sharp curves of the path (radius below ramp_radius, e.g. KITTI 01's 98 degree turn)
// are drawn as a single-lane ramp between guard rails. The camera drives in the middle lane
// (with two lanes, the right one) of the right-hand carriageway.
struct HighwayOptions {
  int lanes = 3;                // per direction
  double traffic_per_km = 5.0;  // vehicles per km and direction
  double lane_width = 3.75;     // m
  double ramp_radius = 250.0;   // m: sharper curves of the path are ramps
  // Throws OptionError naming the bad field (synth/synthetic_config.h names its key).
  void Validate() const;
};

// The lateral offsets of the highway's parts (positive to the right of the path), from its
// options: what the world builder places and the ground's cross-section paint.
struct HighwayProfile {
  explicit HighwayProfile(const HighwayOptions& options);
  int lanes = 0;        // those of the options
  int camera_lane = 0;  // counted from the right, 0 = the outer lane
  double lane_width = 0.0;
  double right_edge = 0.0;      // the own carriageway's outer edge line
  double left_edge = 0.0;       // its inner edge line, at the median
  double median = 0.0;          // centre of the median (its guard rails are 0.3 m either side)
  double opposite_inner = 0.0;  // the opposite carriageway's inner and outer edge lines
  double opposite_outer = 0.0;
  double right_rail = 0.0;  // outer guard rails
  double opposite_rail = 0.0;
  // Ramps: one lane centred on the path.
  double ramp_right_rail = 0.0, ramp_left_rail = 0.0;
  // Centre of lane k (from the right) of the own carriageway, and of the opposite one (from its
  // outer edge, k = 0 the opposite outer lane).
  double OwnLane(int k) const;
  double OppositeLane(int k) const;
  // RoadSegment::profile values.
  static constexpr uint8_t kCarriageway = 0, kRamp = 1;
  // The ground across the road for both profiles, indexed by kCarriageway and kRamp.
  std::vector<RoadCrossSection> CrossSections() const;
};

// The highway around the camera path (T_world_camera of every frame, world = first camera).
// From `world`: the seed, the camera height, the frame interval and the grid's cell size.
// Deterministic in its arguments. Throws InputError for bad options or an empty path.
SyntheticWorld HighwayWorld(const std::vector<Pose>& T_w_c, const SyntheticWorldOptions& world,
                            const HighwayOptions& options);

}  // namespace stereovo
