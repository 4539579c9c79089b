#include "synth/view_bins.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/Geometry>

#include "synth/highway.h"
#include "synth/options.h"
#include "synth/trajectory.h"
#include "synth/world.h"

namespace stereovo {
namespace {

constexpr double kTMin = 0.05, kTMax = 2000.0;

StereoCamera SmallCamera() {
  StereoCamera cam;
  cam.fx = cam.fy = 200.0;
  cam.cx = 160.0;  // an integer: the rays of column 160 have no x component in the camera
  cam.cy = 60.0;
  cam.baseline = 0.54;
  cam.width = 321;
  cam.height = 121;
  return cam;
}

// Number of pixels (every `step`-th in both directions) where the binned trace differs from the
// grid walk in any field of the hit.
int CountDifferences(const SyntheticWorld& world, const StereoCamera& cam, const Pose& T,
                     const std::vector<ScenePrimitive>& dynamic, int step, std::string* first) {
  const SceneViewBins bins(world.scene(), cam, T, dynamic.data(), static_cast<int>(dynamic.size()),
                           kTMin, kTMax);
  const Eigen::Matrix3d R = T.linear();
  const Eigen::Vector3d col_x = R.col(0) / cam.fx;
  int differ = 0;
  for (int v = 0; v < cam.height; v += step) {
    const Eigen::Vector3d row_base =
        R * Eigen::Vector3d(-cam.cx / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    for (int u = 0; u < cam.width; u += step) {
      const Eigen::Vector3d d = row_base + u * col_x;
      SurfaceHit a, b;
      const bool ha = world.scene().Trace(T.translation(), d, kTMin, kTMax, dynamic.data(),
                                          static_cast<int>(dynamic.size()), &a);
      const bool hb = bins.Trace(u, v, d, &b);
      const bool same =
          ha == hb &&
          (!ha || (a.t == b.t && a.primitive == b.primitive && a.dynamic == b.dynamic &&
                   a.point == b.point && a.normal == b.normal && a.uv == b.uv && a.face == b.face));
      if (!same && differ++ == 0) {
        *first = "pixel " + std::to_string(u) + ", " + std::to_string(v) + ": t " +
                 std::to_string(a.t) + " / " + std::to_string(b.t) + ", primitive " +
                 std::to_string(a.primitive) + " / " + std::to_string(b.primitive);
      }
    }
  }
  return differ;
}

TEST(SceneViewBins, SameHitsAsTheGridWalkAlongAStreet) {
  const std::vector<Pose> path = GenerateSyntheticTrajectory(120, 8);
  SyntheticWorldOptions wo;
  wo.seed = 8;
  wo.moving_objects = 12;  // cars overlapping each other: coplanar roofs tie exactly
  const SyntheticWorld world = SyntheticWorld::AlongPath(path, wo);
  const StereoCamera cam = SmallCamera();
  Pose right = Pose::Identity();
  right.translation() = Eigen::Vector3d(cam.baseline, 0.0, 0.0);
  for (int i = 0; i < 120; i += 17) {
    const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(i);
    for (const Pose& T : {path[i], Pose(path[i] * right)}) {
      std::string first;
      EXPECT_EQ(CountDifferences(world, cam, T, dynamic, 1, &first), 0)
          << "frame " << i << ": " << first;
    }
  }
  // The full-size camera, every third pixel.
  const StereoCamera kitti = SyntheticSequenceOptions::DefaultCamera();
  std::string first;
  EXPECT_EQ(CountDifferences(world, kitti, path[60], world.DynamicPrimitives(60), 3, &first), 0)
      << first;
}

TEST(SceneViewBins, SameHitsAsTheGridWalkOnTheHighway) {
  // Hills in the ground, far trees, rails and gantries, traffic both ways.
  const std::vector<Pose> path = GenerateSyntheticTrajectory(200, 9);
  SyntheticWorldOptions wo;
  wo.seed = 9;
  const SyntheticWorld world = HighwayWorld(path, wo, HighwayOptions());
  const StereoCamera kitti = SyntheticSequenceOptions::DefaultCamera();
  for (int i = 20; i < 200; i += 60) {
    std::string first;
    EXPECT_EQ(CountDifferences(world, kitti, path[i], world.DynamicPrimitives(i), 3, &first), 0)
        << "frame " << i << ": " << first;
  }
}

TEST(SceneViewBins, SameHitsForUnusualViews) {
  const std::vector<Pose> path = GenerateSyntheticTrajectory(40, 2);
  SyntheticWorldOptions wo;
  wo.seed = 2;
  const SyntheticWorld world = SyntheticWorld::AlongPath(path, wo);
  const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(0);
  const StereoCamera cam = SmallCamera();
  auto pose = [](const Eigen::Vector3d& position, const Eigen::Matrix3d& R) {
    Pose T = Pose::Identity();
    T.linear() = R;
    T.translation() = position;
    return T;
  };
  using Eigen::AngleAxisd;
  const Eigen::Vector3d x = Eigen::Vector3d::UnitX(), y = Eigen::Vector3d::UnitY();
  const std::vector<Pose> views = {
      // Rays along the grid axes (yaw 90 degrees: column 160 has no z component).
      pose({0.0, 0.0, 5.0}, AngleAxisd(M_PI / 2, y).toRotationMatrix()),
      pose({0.0, 0.0, 5.0}, AngleAxisd(M_PI, y).toRotationMatrix()),
      // Straight down, straight up, rolled.
      pose({1.0, -3.0, 12.0}, AngleAxisd(M_PI / 2, x).toRotationMatrix()),
      pose({1.0, -3.0, 12.0}, AngleAxisd(-M_PI / 2, x).toRotationMatrix()),
      pose({0.0, 0.0, 20.0},
           (AngleAxisd(0.7, Eigen::Vector3d::UnitZ()) * AngleAxisd(0.3, y)).toRotationMatrix()),
      // High above the street looking down at it, and far outside the grid looking back.
      pose({-5.0, -60.0, 0.0}, AngleAxisd(0.9, x).toRotationMatrix()),
      pose({0.0, -20.0, -900.0}, Eigen::Matrix3d::Identity()),
      // Under the ground.
      pose({0.0, 5.0, 10.0}, Eigen::Matrix3d::Identity()),
  };
  for (size_t k = 0; k < views.size(); ++k) {
    std::string first;
    EXPECT_EQ(CountDifferences(world, cam, views[k], dynamic, 1, &first), 0)
        << "view " << k << ": " << first;
  }
}

TEST(SceneViewBins, SameHitsWithoutGroundAndInsideABox) {
  GroundSpec no_ground;
  no_ground.enabled = false;
  std::vector<ScenePrimitive> prims = {
      ScenePrimitive::Box({0.0, 0.0, 0.0}, {3.0, 2.0, 4.0}, 0.3, Material::kWall, 0.5f, 1),
      ScenePrimitive::Box({0.5, 0.5, 1.0}, {0.5, 0.5, 0.5}, 0.0, Material::kWall, 0.5f, 2),
      ScenePrimitive::Sphere({0.0, -1.0, 8.0}, 1.5, Material::kFoliage, 0.3f, 3),
      ScenePrimitive::Cylinder(2.0, 6.0, -3.0, 1.0, 0.2, Material::kMetal, 0.4f, 4)};
  const SyntheticWorld world = SyntheticWorld::FromPrimitives(prims, no_ground, 5);
  std::string first;
  // From inside the big box (its far faces are not hit: t_min lies inside) and from outside.
  for (const Eigen::Vector3d& p :
       {Eigen::Vector3d(0.0, 0.0, -1.0), Eigen::Vector3d(0.0, -0.5, -12.0)}) {
    Pose T = Pose::Identity();
    T.translation() = p;
    EXPECT_EQ(CountDifferences(world, SmallCamera(), T, {}, 1, &first), 0) << first;
  }
}

}  // namespace
}  // namespace stereovo
