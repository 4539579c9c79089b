#include "synth/courtyard.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synth/flight_trajectory.h"
#include "synth/renderer.h"
#include "synthetic_config_error.h"

namespace stereovo {
namespace {

TEST(Courtyard, WalledYardWithObjectsClearOfTheFlight) {
  const CourtyardOptions yard;
  const std::vector<Eigen::Vector2d> loop = FlightLoop(4, yard);
  const SyntheticWorld world = CourtyardWorld(yard, loop, 1.0, 4);
  int facades = 0, inside = 0;
  for (const ScenePrimitive& p : world.scene().primitives()) {
    if (p.material == Material::kFacade) {
      ++facades;
      continue;
    }
    ++inside;
    const Eigen::Vector4d b = p.FootprintBounds();
    EXPECT_GE(b[0], -0.5 * yard.width);
    EXPECT_LE(b[2], 0.5 * yard.width);
    for (const Eigen::Vector2d& q : loop) {
      const double ex = std::max({b[0] - q.x(), 0.0, q.x() - b[2]});
      const double ez = std::max({b[1] - q.y(), 0.0, q.y() - b[3]});
      ASSERT_GE(std::hypot(ex, ez), 1.0);
    }
  }
  EXPECT_GE(facades, 8);
  EXPECT_GE(inside, 10);
  // Flat ground at y = 0 (seen 0.8 m ahead of a camera 1.4 m up on the loop, where nothing
  // stands); every horizontal ray from there ends on something within the yard.
  const StereoCamera cam{100.0, 100.0, 50.0, 50.0, 0.1, 100, 100};
  const Pose camera(Eigen::Translation3d(loop[0].x(), -1.4, loop[0].y()));
  EXPECT_NEAR(RenderDepth(world, cam, camera, 50, 50 + 100 * 1.4 / 0.8, 0), 0.8, 1e-9);
  for (double yaw = 0.0; yaw < 2 * M_PI; yaw += 0.3) {
    const Pose turned =
        camera * Pose(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix());
    EXPECT_LT(RenderDepth(world, cam, turned, 50, 50, 0), std::hypot(yard.width, yard.depth))
        << "yaw " << yaw;
  }
  // Same seed, same world; another seed, another.
  const SyntheticWorld again = CourtyardWorld(yard, loop, 1.0, 4);
  ASSERT_EQ(again.scene().primitives().size(), world.scene().primitives().size());
  EXPECT_EQ(again.scene().primitives().back().center, world.scene().primitives().back().center);
  const SyntheticWorld other = CourtyardWorld(yard, FlightLoop(5, yard), 1.0, 5);
  EXPECT_NE(other.scene().primitives().back().center, world.scene().primitives().back().center);
}

TEST(Courtyard, RejectsASmallYardNamingTheKey) {
  CourtyardOptions yard;
  yard.depth = 3.0;
  EXPECT_EQ(test::OptionErrorField([&] { CourtyardWorld(yard, {}, 1.0, 1); }), &yard.depth);
  SyntheticSequenceOptions options;
  options.format = SyntheticFormat::kEuroc;
  options.euroc.courtyard = yard;
  const std::string message = test::SyntheticOptionsError(options);
  EXPECT_NE(message.find("synth.courtyard_depth"), std::string::npos) << message;
}

}  // namespace
}  // namespace stereovo
