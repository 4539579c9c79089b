#include "synth/trajectory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synth/world.h"

namespace stereovo {
namespace {

TEST(SyntheticTrajectory, CarLikeDrive) {
  const std::vector<Pose> poses = GenerateSyntheticTrajectory(3000, 3);
  ASSERT_EQ(poses.size(), 3000u);
  EXPECT_TRUE(poses[0].isApprox(Pose::Identity(), 1e-15));
  double turned = 0.0, min_speed = 1e9, max_speed = 0.0, max_yaw_rate = 0.0, min_y = 0, max_y = 0;
  for (size_t i = 1; i < poses.size(); ++i) {
    const Pose d = poses[i - 1].inverse() * poses[i];
    const double speed = d.translation().norm() / 0.1;
    min_speed = std::min(min_speed, speed);
    max_speed = std::max(max_speed, speed);
    const double yaw = RotationAngle(d.linear());
    max_yaw_rate = std::max(max_yaw_rate, yaw / 0.1);
    turned += yaw;
    // Rigid and the camera stays upright (no roll): its x axis is horizontal.
    EXPECT_NEAR(
        (poses[i].linear().transpose() * poses[i].linear() - Eigen::Matrix3d::Identity()).norm(),
        0.0, 1e-12);
    EXPECT_NEAR(poses[i].linear().col(0).y(), 0.0, 1e-12);
    min_y = std::min(min_y, poses[i].translation().y());
    max_y = std::max(max_y, poses[i].translation().y());
  }
  EXPECT_GE(min_speed, 5.0 - 0.01);  // chords of the turns are a little shorter
  EXPECT_LE(max_speed, 15.0 + 1e-6);
  EXPECT_GT(max_speed, 11.0);
  EXPECT_GT(turned, 3 * M_PI / 2);             // several quarter turns
  EXPECT_LT(max_yaw_rate, 6.0 / 10.0 + 0.05);  // turn speed / smallest radius
  EXPECT_GT(max_y - min_y, 0.5);               // slopes
  const std::vector<Pose> again = GenerateSyntheticTrajectory(3000, 3);
  EXPECT_TRUE(again[2999].isApprox(poses[2999], 0.0));
  EXPECT_FALSE(GenerateSyntheticTrajectory(3000, 4)[2999].isApprox(poses[2999], 1e-3));
  EXPECT_THROW(GenerateSyntheticTrajectory(0, 3), InputError);
}

TEST(SyntheticWorld, NothingStaticWithinTheRoadCorridor) {
  const std::vector<Pose> poses = GenerateSyntheticTrajectory(1500, 8);
  SyntheticWorldOptions options;
  options.seed = 8;
  const SyntheticWorld world = SyntheticWorld::AlongPath(poses, options);
  const auto& prims = world.scene().primitives();
  EXPECT_GT(prims.size(), 300u);
  const auto& pts = world.road().points();
  int buildings = 0, trees = 0;
  for (const ScenePrimitive& p : prims) {
    buildings += p.material == Material::kFacade;
    trees += p.material == Material::kFoliage;
    // Sample the footprint outline and test every road point.
    for (int k = 0; k < 64; ++k) {
      const double a = 2 * M_PI * k / 64;
      Eigen::Vector2d q;
      if (p.kind == PrimitiveKind::kBox) {
        const double lu = std::clamp(1.5 * std::cos(a), -1.0, 1.0) * p.half.x();
        const double lw = std::clamp(1.5 * std::sin(a), -1.0, 1.0) * p.half.z();
        q = {p.center.x() + lu * p.cos_yaw - lw * p.sin_yaw,
             p.center.z() + lu * p.sin_yaw + lw * p.cos_yaw};
      } else {
        q = {p.center.x() + p.half.x() * std::cos(a), p.center.z() + p.half.x() * std::sin(a)};
      }
      for (const Eigen::Vector3d& r : pts) {
        ASSERT_GT((q - Eigen::Vector2d(r.x(), r.z())).norm(), options.object_clearance - 1e-6);
      }
    }
  }
  EXPECT_GT(buildings, 50);
  EXPECT_GT(trees, 20);
  // The cameras stay 1.65 m above the ground.
  for (size_t i = 0; i < poses.size(); i += 50) {
    const Eigen::Vector3d c = poses[i].translation();
    EXPECT_NEAR(world.scene().GroundY(c.x(), c.z()) - c.y(), 1.65, 0.05) << "frame " << i;
  }
  // Moving cars are on the road, not in the ground truth world.
  options.moving_objects = 4;
  const SyntheticWorld busy = SyntheticWorld::AlongPath(poses, options);
  EXPECT_EQ(busy.DynamicPrimitives(10).size(), 8u);
  EXPECT_FALSE(busy.DynamicPrimitives(10)[0].center.isApprox(busy.DynamicPrimitives(20)[0].center));
  // Between two frames' times (a right image taken later), between their places on the road.
  const Eigen::Vector3d a = busy.DynamicPrimitives(10)[0].center;
  const Eigen::Vector3d b = busy.DynamicPrimitives(11)[0].center;
  const Eigen::Vector3d mid = busy.DynamicPrimitives(10.5)[0].center;
  EXPECT_GT((b - a).norm(), 0.5);
  EXPECT_LT((mid - 0.5 * (a + b)).norm(), 0.05 * (b - a).norm());
  EXPECT_EQ(busy.scene().primitives().size(), prims.size());
}

}  // namespace
}  // namespace stereovo
