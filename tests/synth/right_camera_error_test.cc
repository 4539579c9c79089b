#include "synth/right_camera_error.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synth/options.h"
#include "synthetic_config_error.h"

namespace stereovo {
namespace {

// A turning drive, frames 0.1 s apart: yaw 0.046 rad and 1 m forward per frame.
std::vector<Pose> TurningPath(int frames) {
  std::vector<Pose> path;
  for (int i = 0; i < frames; ++i) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(0.046 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.2 * i, 0.0, 1.0 * i);
    path.push_back(T);
  }
  return path;
}

RightCameraError TimeOffset(double ms) {
  RightCameraError e;
  e.time_offset_ms = ms;
  return e;
}

double Yaw(const Pose& T) { return Eigen::AngleAxisd(T.linear()).angle(); }

TEST(RightCameraTimeOffset, LeftPoseAtRightImageIsTheFramesPoseAtZeroAndTheNextAtOneInterval) {
  const std::vector<Pose> path = TurningPath(5);
  const double dt = 0.1;
  for (int i = 0; i < 5; ++i) {
    // Exactly the frame's own pose, not a round trip through quaternions.
    EXPECT_TRUE(TimeOffset(0.0).LeftPoseAtRightImage(path, i, dt).matrix() == path[i].matrix());
  }
  // One frame interval (here 20 ms apart): the next frame's pose; back one: the previous one's.
  EXPECT_TRUE(TimeOffset(20.0).LeftPoseAtRightImage(path, 2, 0.02).matrix() == path[3].matrix());
  EXPECT_TRUE(TimeOffset(-20.0).LeftPoseAtRightImage(path, 2, 0.02).matrix() == path[1].matrix());
  // In between: the rotation by slerp and the translation linear in time.
  for (const double ms : {1.0, 5.0, 25.0, 50.0}) {
    const Pose T = TimeOffset(ms).LeftPoseAtRightImage(path, 2, dt);
    const double u = 1e-3 * ms / dt;
    EXPECT_NEAR(Yaw(T), 0.046 * (2 + u), 1e-12) << ms;
    EXPECT_NEAR((T.translation() - Eigen::Vector3d(0.2 * (2 + u), 0.0, 2 + u)).norm(), 0.0, 1e-12)
        << ms;
    EXPECT_NEAR((T.linear().col(1) - Eigen::Vector3d::UnitY()).norm(), 0.0, 1e-12) << ms;
  }
  const Pose before = TimeOffset(-30.0).LeftPoseAtRightImage(path, 2, dt);
  EXPECT_NEAR(Yaw(before), 0.046 * 1.7, 1e-12);
  EXPECT_NEAR(before.translation().z(), 1.7, 1e-12);
}

TEST(RightCameraTimeOffset, LeftPoseAtRightImageExtrapolatesBeyondTheEnds) {
  const std::vector<Pose> path = TurningPath(4);
  const Pose first = TimeOffset(-40.0).LeftPoseAtRightImage(path, 0, 0.1);
  EXPECT_NEAR(first.translation().z(), -0.4, 1e-12);
  EXPECT_NEAR(first.translation().x(), -0.08, 1e-12);
  // The yaw goes on turning the same way, to -0.4 frames' worth.
  EXPECT_NEAR(Eigen::AngleAxisd(first.linear()).axis().y() * Yaw(first), -0.046 * 0.4, 1e-12);
  const Pose last = TimeOffset(50.0).LeftPoseAtRightImage(path, 3, 0.1);
  EXPECT_NEAR(Yaw(last), 0.046 * 3.5, 1e-12);
  EXPECT_NEAR(last.translation().z(), 3.5, 1e-12);
  // A one-frame path has nothing to interpolate: the right image is taken from its pose.
  const std::vector<Pose> one = TurningPath(1);
  EXPECT_TRUE(TimeOffset(10.0).LeftPoseAtRightImage(one, 0, 0.1).matrix() == one[0].matrix());
  EXPECT_THROW(TimeOffset(10.0).LeftPoseAtRightImage(path, 4, 0.1), InputError);
  EXPECT_THROW(TimeOffset(10.0).LeftPoseAtRightImage(path, 0, 0.0), InputError);
}

TEST(RightCameraTimeOffset, ValidatedNamingTheKey) {
  const StereoCamera cam = SyntheticSequenceOptions::DefaultCamera();
  EXPECT_TRUE(TimeOffset(0.0).IsExact());
  EXPECT_FALSE(TimeOffset(1.0).IsExact());
  for (const double ok : {-50.0, -1.0, 0.5, 50.0}) EXPECT_NO_THROW(TimeOffset(ok).Validate(cam));
  for (const double bad : {-50.5, 51.0, 1e9, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()}) {
    SyntheticSequenceOptions options;
    options.right_error = TimeOffset(bad);
    const RightCameraError& r = options.right_error;
    EXPECT_EQ(test::OptionErrorField([&] { r.Validate(cam); }), &r.time_offset_ms) << bad;
    const std::string message = test::SyntheticOptionsError(options);
    EXPECT_NE(message.find("synth.right_time_offset_ms"), std::string::npos)
        << bad << ": " << message;
  }
  // The YAML key, in both formats.
  auto error = [](const std::string& yaml, SyntheticFormat format = SyntheticFormat::kKitti) {
    return test::SyntheticConfigError(yaml, format);
  };
  EXPECT_EQ(error("  right_time_offset_ms: -3.5\n"), "");
  EXPECT_EQ(error("  right_time_offset_ms: 2\n", SyntheticFormat::kEuroc), "");
  for (const std::string bad : {"60", "-51", "fast"}) {
    const std::string message = error("  right_time_offset_ms: " + bad + "\n");
    EXPECT_NE(message.find("synth.right_time_offset_ms"), std::string::npos)
        << bad << ": " << message;
  }
  EXPECT_NE(error("  right_time_offset_ms: 70\n", SyntheticFormat::kEuroc)
                .find("synth.right_time_offset_ms"),
            std::string::npos);
  // The euroc format still rejects the calibration errors it does not render.
  EXPECT_NE(error("  right_cx_offset: 1\n", SyntheticFormat::kEuroc).find("synth.right_cx_offset"),
            std::string::npos);
}

}  // namespace
}  // namespace stereovo
