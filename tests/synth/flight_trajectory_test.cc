#include "synth/flight_trajectory.h"

#include <cmath>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synthetic_config_error.h"

namespace stereovo {
namespace {

TEST(FlightTrajectory, SlowGentleLoopInsideTheCourtyard) {
  const CourtyardOptions yard;
  const FlightTrajectoryOptions options;
  for (uint64_t seed : {1, 4, 9}) {
    const std::vector<Pose> poses = GenerateFlightTrajectory(400, seed, yard, options);
    ASSERT_EQ(poses.size(), 400u);
    double length = 0.0, max_speed = 0.0, max_rate = 0.0;
    for (size_t i = 0; i < poses.size(); ++i) {
      const Pose& T = poses[i];
      EXPECT_NEAR((T.linear().transpose() * T.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0,
                  1e-12);
      // Inside the yard, 2 m from its walls, at 1.2 to 1.6 m above the ground.
      const Eigen::Vector3d p = T.translation();
      EXPECT_LT(std::abs(p.x()), 0.5 * yard.width - 2.0);
      EXPECT_LT(std::abs(p.z()), 0.5 * yard.depth - 2.0);
      EXPECT_GT(-p.y(), options.height - 0.21);
      EXPECT_LT(-p.y(), options.height + 0.21);
      // Looking a little down (the camera's z axis towards +y), not upside down.
      EXPECT_GT(T.linear().col(2).y(), 0.0);
      EXPECT_GT(T.linear().col(1).y(), 0.9);
      if (i == 0) continue;
      const Pose d = poses[i - 1].inverse() * T;
      const double speed = d.translation().norm() / options.frame_interval;
      length += d.translation().norm();
      max_speed = std::max(max_speed, speed);
      max_rate = std::max(max_rate, RotationAngle(d.linear()) / options.frame_interval);
    }
    const double mean_speed = length / (399 * options.frame_interval);
    EXPECT_GT(mean_speed, 0.6 * options.speed) << "seed " << seed;
    EXPECT_LT(mean_speed, 1.3 * options.speed) << "seed " << seed;
    EXPECT_LT(max_speed, 1.26 * options.speed) << "seed " << seed;
    EXPECT_LT(max_rate, 0.8) << "seed " << seed;  // rad/s
  }
  // Deterministic; the seed changes the loop; a longer flight starts the same way.
  EXPECT_EQ(GenerateFlightTrajectory(50, 4, yard)[49].matrix(),
            GenerateFlightTrajectory(50, 4, yard)[49].matrix());
  EXPECT_EQ(GenerateFlightTrajectory(80, 4, yard)[30].matrix(),
            GenerateFlightTrajectory(31, 4, yard)[30].matrix());
  EXPECT_GT((GenerateFlightTrajectory(50, 4, yard)[49].translation() -
             GenerateFlightTrajectory(50, 5, yard)[49].translation())
                .norm(),
            0.1);
}

TEST(FlightTrajectory, LoopIsClosedAndSmooth) {
  const std::vector<Eigen::Vector2d> loop = FlightLoop(4, CourtyardOptions());
  ASSERT_GT(loop.size(), 1000u);
  EXPECT_EQ(loop.front(), loop.back());
  for (size_t i = 1; i < loop.size(); ++i) EXPECT_LT((loop[i] - loop[i - 1]).norm(), 0.02);
}

TEST(FlightTrajectory, RejectsBadOptionsNamingTheKey) {
  FlightTrajectoryOptions o;
  o.speed = 0.0;
  EXPECT_EQ(test::OptionErrorField([&] { GenerateFlightTrajectory(10, 1, CourtyardOptions(), o); }),
            &o.speed);
  SyntheticSequenceOptions options;
  options.format = SyntheticFormat::kEuroc;
  options.euroc.flight = o;
  const std::string message = test::SyntheticOptionsError(options);
  EXPECT_NE(message.find("synth.flight_speed"), std::string::npos) << message;
  o = FlightTrajectoryOptions();
  o.height = 5.0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(GenerateFlightTrajectory(0, 1, CourtyardOptions()), InputError);
  CourtyardOptions small;
  small.width = 4.0;
  EXPECT_THROW(FlightLoop(1, small), InputError);
}

}  // namespace
}  // namespace stereovo
