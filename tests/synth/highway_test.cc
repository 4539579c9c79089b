#include "synth/highway.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synth/renderer.h"
#include "synth/synthetic_config.h"
#include "synthetic_config_error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

// A fast drive, 2.5 m a frame (25 m/s): 250 m straight along z, a right turn of radius 40 m
// (a ramp) and 150 m straight along x.
std::vector<Pose> RampDrive() {
  std::vector<Pose> poses;
  auto add = [&](double x, double z, double heading) {
    Pose T = Pose::Identity();
    T.linear().col(0) = Eigen::Vector3d(std::cos(heading), 0.0, -std::sin(heading));
    T.linear().col(1) = Eigen::Vector3d(0.0, 1.0, 0.0);
    T.linear().col(2) = Eigen::Vector3d(std::sin(heading), 0.0, std::cos(heading));
    T.translation() = Eigen::Vector3d(x, 0.0, z);
    poses.push_back(T);
  };
  constexpr double kStep = 2.5, kRadius = 40.0;
  for (double s = 0.0; s < 250.0; s += kStep) add(0.0, s, 0.0);
  for (double a = 0.0; a < 0.5 * M_PI; a += kStep / kRadius) {
    add(kRadius * (1.0 - std::cos(a)), 250.0 + kRadius * std::sin(a), a);
  }
  for (double s = 0.0; s < 150.0; s += kStep) add(kRadius + s, 250.0 + kRadius, 0.5 * M_PI);
  return poses;
}

SyntheticWorldOptions WorldOptions(uint64_t seed) {
  SyntheticWorldOptions o;
  o.seed = seed;
  return o;
}

// One world for the tests that only look at it.
const SyntheticWorld& Highway() {
  static const SyntheticWorld world = HighwayWorld(RampDrive(), WorldOptions(3), HighwayOptions());
  return world;
}

TEST(HighwayProfile, CameraInTheMiddleLaneAndBandsInOrder) {
  const HighwayProfile hp{HighwayOptions()};
  EXPECT_EQ(hp.camera_lane, 1);
  EXPECT_NEAR(hp.OwnLane(1), 0.0, 1e-12);
  EXPECT_NEAR(hp.OwnLane(0), 3.75, 1e-12);
  EXPECT_LT(hp.opposite_outer, hp.opposite_inner);
  EXPECT_LT(hp.opposite_inner, hp.median);
  EXPECT_LT(hp.median, hp.left_edge);
  EXPECT_GT(hp.OppositeLane(0), hp.opposite_outer);
  EXPECT_LT(hp.OppositeLane(2), hp.opposite_inner);
  HighwayOptions two;
  two.lanes = 2;
  EXPECT_EQ(HighwayProfile(two).camera_lane, 0);
  EXPECT_NEAR(HighwayProfile(two).OwnLane(0), 0.0, 1e-12);
  const std::vector<RoadCrossSection> sections = hp.CrossSections();
  ASSERT_EQ(sections.size(), 2u);
  for (const RoadCrossSection& c : sections) {
    // Bands side by side from left to right, and every painted line on asphalt.
    for (size_t i = 0; i + 1 < c.bands.size(); ++i) {
      EXPECT_LT(c.bands[i].lateral_lo, c.bands[i].lateral_hi);
      EXPECT_DOUBLE_EQ(c.bands[i].lateral_hi, c.bands[i + 1].lateral_lo);
    }
    for (const RoadLine& l : c.lines) {
      bool on_asphalt = false;
      for (const RoadBand& b : c.bands) {
        on_asphalt |= b.cover == GroundCover::kAsphalt &&
                      l.lateral - 0.5 * l.width >= b.lateral_lo &&
                      l.lateral + 0.5 * l.width <= b.lateral_hi;
      }
      EXPECT_TRUE(on_asphalt) << l.lateral;
    }
  }
  // Lane lines of three lanes each way: two dashed per carriageway.
  int dashed = 0;
  for (const RoadLine& l : sections[HighwayProfile::kCarriageway].lines) dashed += l.duty < 1.0;
  EXPECT_EQ(dashed, 4);
}

TEST(HighwayWorld, RoadFollowsThePathAndTheSharpTurnIsARamp) {
  const SyntheticWorld& world = Highway();
  const SyntheticScene& scene = world.scene();
  const std::vector<Pose> poses = RampDrive();
  int ramp = 0, carriageway = 0;
  for (size_t i = 0; i < poses.size(); i += 4) {
    const Eigen::Vector3d c = poses[i].translation();
    double lateral = 0.0, s = 0.0;
    int profile = -1;
    ASSERT_TRUE(scene.NearestRoad(c.x(), c.z(), &lateral, &s, &profile)) << i;
    EXPECT_LT(std::abs(lateral), 0.05) << i;
    // The ground under the camera is the road, 1.65 m down.
    EXPECT_NEAR(scene.GroundY(c.x(), c.z()), c.y() + 1.65, 0.02) << i;
    const bool in_turn = c.z() > 255.0 && c.x() < 35.0;
    const bool far_from_turn = c.z() < 150.0 || c.x() > 140.0;
    if (in_turn) {
      EXPECT_EQ(profile, HighwayProfile::kRamp) << i;
      ++ramp;
    }
    if (far_from_turn) {
      EXPECT_EQ(profile, HighwayProfile::kCarriageway) << i;
      ++carriageway;
    }
  }
  EXPECT_GT(ramp, 3);
  EXPECT_GT(carriageway, 15);
}

TEST(HighwayWorld, NothingNextToTheCamerasAndTheFurnitureIsThere) {
  const SyntheticWorld& world = Highway();
  const SyntheticScene& scene = world.scene();
  int rails = 0, signs = 0, trees = 0;
  for (const ScenePrimitive& p : scene.primitives()) {
    rails += p.material == Material::kMetal;
    signs += p.material == Material::kSign;
    trees += p.material == Material::kFoliage;
  }
  EXPECT_GT(rails, 200);
  EXPECT_GT(signs, 0);
  EXPECT_GT(trees, 50);
  // Rays in every horizontal direction from every camera, and up, meet nothing within 1.5 m
  // (static or moving); the gantries pass more than 4 m overhead.
  const std::vector<Pose> poses = RampDrive();
  for (size_t i = 0; i < poses.size(); ++i) {
    const std::vector<ScenePrimitive> dynamic = world.DynamicPrimitives(static_cast<int>(i));
    const Eigen::Vector3d o = poses[i].translation();
    SurfaceHit hit;
    for (int k = 0; k < 24; ++k) {
      const double a = 2.0 * M_PI * k / 24;
      EXPECT_FALSE(scene.Trace(o, {std::cos(a), 0.0, std::sin(a)}, 1e-3, 1.5, dynamic.data(),
                               static_cast<int>(dynamic.size()), &hit))
          << "frame " << i << " direction " << k;
    }
    EXPECT_FALSE(scene.Trace(o, {0.0, -1.0, 0.0}, 1e-3, 4.0, dynamic.data(),
                             static_cast<int>(dynamic.size()), &hit))
        << "frame " << i;
  }
  // ... while the guard rails stand a few metres to the side.
  SurfaceHit rail;
  const Eigen::Vector3d o = poses[20].translation() + Eigen::Vector3d(0.0, 0.9, 0.0);
  ASSERT_TRUE(scene.Trace(o, {1.0, 0.0, 0.0}, 1e-3, 30.0, nullptr, 0, &rail));
  EXPECT_LT(rail.t, 10.0);
}

TEST(HighwayWorld, HillsRiseAwayFromTheRoad) {
  const SyntheticScene& scene = Highway().scene();
  // Along the first straight (x = 0, ground at y = 1.65): flat within 30 m, hills beyond 200 m.
  double near_rise = 0.0, far_rise = 0.0;
  for (double z = 0.0; z < 240.0; z += 8.0) {
    for (const double x : {-30.0, 30.0})
      near_rise = std::max(near_rise, 1.65 - scene.GroundY(x, z));
    for (const double x : {-280.0, -220.0, 220.0, 280.0}) {
      far_rise = std::max(far_rise, 1.65 - scene.GroundY(x, z));
    }
  }
  EXPECT_LT(near_rise, 0.05);
  EXPECT_GT(far_rise, 5.0);
}

TEST(HighwayWorld, TrafficBothWaysAtHighwaySpeedBesideTheCamerasLane) {
  const SyntheticWorld& world = Highway();
  const SyntheticScene& scene = world.scene();
  const std::vector<ScenePrimitive> a = world.DynamicPrimitives(20);
  const std::vector<ScenePrimitive> b = world.DynamicPrimitives(21);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GT(a.size(), 4u);
  int with = 0, oncoming = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    double lateral = 0.0, s = 0.0;
    ASSERT_TRUE(scene.NearestRoad(a[i].center.x(), a[i].center.z(), &lateral, &s));
    EXPECT_GT(std::abs(lateral), 2.5) << "vehicle part " << i << " in the camera's lane";
    const Eigen::Vector3d step = b[i].center - a[i].center;
    const double speed = step.norm() / 0.1;
    if (speed > 100.0) continue;  // wrapped round its stretch of road
    EXPECT_GT(speed, 20.0);
    EXPECT_LT(speed, 40.0);
    const Eigen::Vector2d t = world.road().TangentAt(s);
    const double along = step.x() * t.x() + step.z() * t.y();
    (along > 0.0 ? with : oncoming) += 1;
    // Oncoming traffic keeps to the left carriageway.
    if (along < 0.0) {
      EXPECT_LT(lateral, -10.0);
    }
  }
  EXPECT_GT(with, 0);
  EXPECT_GT(oncoming, 0);
}

TEST(HighwayWorld, DeterministicForSeedAndThreadCount) {
  const std::vector<Pose> poses = RampDrive();
  const SyntheticWorld& a = Highway();
  const SyntheticWorld b = HighwayWorld(poses, WorldOptions(3), HighwayOptions());
  const SyntheticWorld c = HighwayWorld(poses, WorldOptions(4), HighwayOptions());
  ASSERT_EQ(a.scene().primitives().size(), b.scene().primitives().size());
  for (size_t i = 0; i < a.scene().primitives().size(); ++i) {
    EXPECT_EQ(a.scene().primitives()[i].center, b.scene().primitives()[i].center);
  }
  StereoCamera cam;
  cam.fx = cam.fy = 160.0;
  cam.cx = 120.0;
  cam.cy = 40.0;
  cam.baseline = 0.54;
  cam.width = 240;
  cam.height = 80;
  SyntheticImageOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const StereoImages ia = RenderStereoPair(a, cam, poses[60], 60, one);
  const StereoImages ib = RenderStereoPair(b, cam, poses[60], 60, three);
  const StereoImages ic = RenderStereoPair(c, cam, poses[60], 60, one);
  EXPECT_EQ(cv::countNonZero(ia.left != ib.left), 0);
  EXPECT_EQ(cv::countNonZero(ia.right != ib.right), 0);
  EXPECT_GT(cv::countNonZero(ia.left != ic.left), 0);
}

TEST(HighwayOptions, RejectsBadValuesNamingTheKey) {
  // Validate() names the field, the key table its key.
  SyntheticSequenceOptions options;
  options.scene = SyntheticSceneKind::kHighway;
  HighwayOptions& o = options.highway;
  auto error = [&] {
    EXPECT_NE(test::OptionErrorField([&] { o.Validate(); }), nullptr);
    return test::SyntheticOptionsError(options);
  };
  EXPECT_EQ(test::SyntheticOptionsError(options), "");
  o.lanes = 1;
  EXPECT_EQ(test::OptionErrorField([&] { o.Validate(); }), &o.lanes);
  EXPECT_NE(error().find("synth.lanes"), std::string::npos);
  o = HighwayOptions();
  o.traffic_per_km = -1.0;
  EXPECT_EQ(test::OptionErrorField([&] { o.Validate(); }), &o.traffic_per_km);
  EXPECT_NE(error().find("synth.traffic_per_km"), std::string::npos);
  o = HighwayOptions();
  o.ramp_radius = 0.0;
  EXPECT_EQ(test::OptionErrorField([&] { o.Validate(); }), &o.ramp_radius);
  EXPECT_NE(error().find("synth.ramp_radius"), std::string::npos);
}

TEST(SyntheticHighwayOptions, SceneKeysAreCheckedNamingTheKey) {
  const auto error = &test::SyntheticConfigError;
  const SyntheticFormat kitti = SyntheticFormat::kKitti, euroc = SyntheticFormat::kEuroc;
  EXPECT_NE(error("  scene: motorway\n", kitti).find("synth.scene"), std::string::npos);
  EXPECT_NE(error("  scene: highway\n", euroc).find("synth.scene"), std::string::npos);
  EXPECT_NE(error("  scene: highway\n  building_probability: 0.2\n", kitti)
                .find("synth.building_probability"),
            std::string::npos);
  EXPECT_NE(error("  scene: highway\n  moving_objects: 5\n", kitti).find("synth.moving_objects"),
            std::string::npos);
  EXPECT_NE(error("  lanes: 2\n", kitti).find("synth.lanes"), std::string::npos);
  EXPECT_NE(error("  scene: highway\n  lanes: 9\n", kitti).find("synth.lanes"), std::string::npos);
  EXPECT_EQ(error("  scene: highway\n  lanes: 2\n  traffic_per_km: 3\n  noise_sigma: 2\n", kitti),
            "");
  EXPECT_EQ(error("  scene: street\n  moving_objects: 5\n", kitti), "");
}

TEST(SyntheticHighwayCommand, RendersAndRejectsEurocAndUnknownScenes) {
  test::TempDir dir;
  const std::string bin = test::StereovoBinary();
  test::WriteTextFile(dir / "small.yaml",
                      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n  lanes: 2\n");
  std::string out;
  ASSERT_EQ(test::RunShell(bin + " synth --scene highway --output " + (dir / "root") +
                               " --frames 2 --seed 4 --config " + (dir / "small.yaml"),
                           &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "root/sequences/00/image_1/000001.png"));
  test::WriteTextFile(dir / "highway.yaml", "%YAML:1.0\nsynth:\n  scene: highway\n");
  for (const std::string& flags :
       {std::string("--scene highway --format euroc"), std::string("--scene motorway"),
        std::string("--format euroc --config ") + (dir / "highway.yaml")}) {
    EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "x") + " --frames 1 " + flags, &out),
              2)
        << flags;
    EXPECT_NE(out.find("synth.scene"), std::string::npos) << flags << ": " << out;
  }
  test::WriteTextFile(dir / "bad.yaml", "%YAML:1.0\nsynth:\n  scene: motorway\n");
  EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "x") + " --frames 1 --config " +
                               (dir / "bad.yaml"),
                           &out),
            2);
  EXPECT_NE(out.find("synth.scene"), std::string::npos) << out;
}

}  // namespace
}  // namespace stereovo
