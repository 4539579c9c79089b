#include "synth/world.h"

#include <cmath>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>

#include "synth/options.h"
#include "synth/renderer.h"
#include "synthetic_config_error.h"

namespace stereovo {
namespace {

constexpr double kPeriod = 50.0;

// KITTI's rectified camera at half resolution (620x188), as tests/backend/odometry_test.cc.
StereoCamera HalfKittiCamera() {
  StereoCamera cam;
  cam.fx = cam.fy = 359.428;
  cam.cx = 303.5964;
  cam.cy = 92.6079;
  cam.baseline = 0.54;
  cam.width = 620;
  cam.height = 188;
  return cam;
}

// A straight road along z: one camera every metre from z = 0 to 259 (the road continues 120 m
// beyond both ends, so its arc length is z + 120).
std::vector<Pose> StraightPath() {
  std::vector<Pose> path;
  for (int i = 0; i < 260; ++i) {
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(0.0, 0.0, i);
    path.push_back(T);
  }
  return path;
}

SyntheticWorld StraightStreet(double roadside_period) {
  SyntheticWorldOptions options;
  options.seed = 5;
  options.moving_objects = 0;  // only the static world repeats
  options.roadside_period = roadside_period;
  return SyntheticWorld::AlongPath(StraightPath(), options);
}

// The left view, noise-free, from z on the road.
cv::Mat View(const SyntheticWorld& world, double z) {
  Pose T = Pose::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.0, z);
  const cv::Mat radiance = RenderRadiance(world, HalfKittiCamera(), T, 0.0, 2);
  cv::Mat grey;
  radiance.convertTo(grey, CV_8U, 215.0);
  return grey;
}

double MeanAbsoluteDifference(const cv::Mat& a, const cv::Mat& b) {
  cv::Mat d;
  cv::absdiff(a, b, d);
  return cv::mean(d)[0];
}

// ORB matches (mutual nearest neighbours within 40 bits) between two views that lie within
// 2 px of the same image position: what makes two views look like one place to a matcher.
int SamePlaceOrbMatches(const cv::Mat& a, const cv::Mat& b) {
  const cv::Ptr<cv::ORB> orb = cv::ORB::create(1000);
  std::vector<cv::KeyPoint> ka, kb;
  cv::Mat da, db;
  orb->detectAndCompute(a, cv::noArray(), ka, da);
  orb->detectAndCompute(b, cv::noArray(), kb, db);
  if (da.empty() || db.empty()) return 0;
  std::vector<cv::DMatch> matches;
  cv::BFMatcher(cv::NORM_HAMMING, true).match(da, db, matches);
  int same = 0;
  for (const cv::DMatch& m : matches) {
    const cv::Point2f d = ka[m.queryIdx].pt - kb[m.trainIdx].pt;
    if (m.distance <= 40 && d.x * d.x + d.y * d.y <= 4.0f) ++same;
  }
  return same;
}

// Every static primitive with its centre at z in [0, 100) has a twin one period on: the same
// solid, material, texture seed and parameters, moved by the period along the road.
int PrimitivesWithATwin(const SyntheticWorld& world, double period, int* counted) {
  const std::vector<ScenePrimitive>& prims = world.scene().primitives();
  int twins = 0;
  *counted = 0;
  for (const ScenePrimitive& p : prims) {
    if (p.center.z() < 0.0 || p.center.z() >= 100.0) continue;
    ++*counted;
    const Eigen::Vector3d moved = p.center + Eigen::Vector3d(0.0, 0.0, period);
    for (const ScenePrimitive& q : prims) {
      if (q.kind == p.kind && q.material == p.material && q.seed == p.seed &&
          q.albedo == p.albedo && q.param0 == p.param0 && q.param1 == p.param1 &&
          (q.center - moved).norm() < 1e-9 && (q.half - p.half).norm() < 1e-12 &&
          std::abs(q.cos_yaw - p.cos_yaw) < 1e-12 && std::abs(q.sin_yaw - p.sin_yaw) < 1e-12) {
        ++twins;
        break;
      }
    }
  }
  return twins;
}

TEST(RepeatingRoadside, EveryObjectHasItsTwinOnePeriodOn) {
  int counted = 0;
  EXPECT_EQ(PrimitivesWithATwin(StraightStreet(kPeriod), kPeriod, &counted), counted);
  EXPECT_GT(counted, 20);  // buildings, trees, lamps, cars on both sides
  const int unrepeated = PrimitivesWithATwin(StraightStreet(0.0), kPeriod, &counted);
  EXPECT_GT(counted, 20);
  EXPECT_LT(unrepeated, counted / 10);
}

TEST(RepeatingRoadside, ViewsOnePeriodApartLookAlike) {
  const SyntheticWorld repeated = StraightStreet(kPeriod);
  const cv::Mat here = View(repeated, 100.0);
  const cv::Mat period_on = View(repeated, 100.0 + kPeriod);
  const cv::Mat half_period_on = View(repeated, 100.0 + 0.5 * kPeriod);
  const double same = MeanAbsoluteDifference(here, period_on);
  const double other = MeanAbsoluteDifference(here, half_period_on);
  EXPECT_LT(same, 0.1 * other) << same << " vs " << other;
  const int same_matches = SamePlaceOrbMatches(here, period_on);
  EXPECT_GT(same_matches, 300);
  EXPECT_GT(same_matches, 10 * SamePlaceOrbMatches(here, half_period_on));
}

TEST(RepeatingRoadside, WithoutRepetitionViewsOnePeriodApartDiffer) {
  const SyntheticWorld street = StraightStreet(0.0);
  const cv::Mat here = View(street, 100.0);
  const double same = MeanAbsoluteDifference(here, View(street, 100.0 + kPeriod));
  const double other = MeanAbsoluteDifference(here, View(street, 100.0 + 0.5 * kPeriod));
  EXPECT_GT(same, 0.5 * other) << same << " vs " << other;
  EXPECT_LT(SamePlaceOrbMatches(here, View(street, 100.0 + kPeriod)), 50);
}

TEST(RepeatingRoadside, PeriodIsZeroOrAtLeastTwentyMetres) {
  SyntheticSequenceOptions options;
  options.world.roadside_period = 19.5;
  EXPECT_EQ(test::SyntheticOptionsError(options),
            "config key 'synth.repeat_roadside_m': must be 0 (off) or within [20, 1e5) m, got "
            "19.500000");
  options.world.roadside_period = -1.0;
  EXPECT_NE(test::SyntheticOptionsError(options).find("synth.repeat_roadside_m"),
            std::string::npos);
  options.world.roadside_period = 20.0;
  EXPECT_EQ(test::SyntheticOptionsError(options), "");
  options.scene = SyntheticSceneKind::kHighway;
  EXPECT_EQ(test::SyntheticOptionsError(options),
            "config key 'synth.repeat_roadside_m': applies to --scene street only (the highway "
            "has synth.lanes and synth.traffic_per_km)");
  EXPECT_EQ(test::SyntheticConfigError("  repeat_roadside_m: 10\n"),
            "config key 'synth.repeat_roadside_m': must be 0 (off) or within [20, 1e5) m, got "
            "10.000000");
  EXPECT_NE(test::SyntheticConfigError("  repeat_roadside_m: 30\n", SyntheticFormat::kEuroc)
                .find("the street does not apply to the euroc format's courtyard"),
            std::string::npos);
  EXPECT_EQ(test::SyntheticConfigError("  repeat_roadside_m: 30\n"), "");
}

}  // namespace
}  // namespace stereovo
