#include "frontend/frontend.h"

#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 360;
constexpr double kDepth = 10.0;  // fronto-parallel textured plane, metres

// A stereo pair of the plane seen from a left camera at x = tx (metres, world frame = the
// camera at tx = 0). A plane at depth Z moves by fx * tx / Z pixels when the camera moves by
// tx; the right camera sits `baseline` further along x.
StereoFrame RenderPlane(const StereoCamera& cam, const cv::Mat& texture, double tx, int index) {
  StereoFrame f;
  f.index = index;
  f.left = test::ShiftX(texture, -cam.fx * tx / kDepth, kWidth);
  f.right = test::ShiftX(texture, -cam.fx * (tx + cam.baseline) / kDepth, kWidth);
  return f;
}

std::vector<MapPoint> MapFromFrame(const StereoFeatures& sf) {
  std::vector<MapPoint> map;
  for (size_t i = 0; i < sf.size(); ++i) {
    if (!sf.HasDepth(i)) continue;
    MapPoint mp;
    mp.id = static_cast<int>(map.size());
    mp.p_w = sf.points[i];  // frame A is the world frame
    mp.descriptor = sf.left.descriptors.row(static_cast<int>(i)).clone();
    mp.octave = sf.left.keypoints[i].octave;
    map.push_back(mp);
  }
  return map;
}

class FrontendPlane : public ::testing::Test {
 protected:
  void SetUp() override {
    cam_ = test::MakeCamera(kWidth, kHeight, 500.0, 0.5);  // disparity 25 px at 10 m
    texture_ = test::MakeTexture(cv::Size(kWidth + 160, kHeight), 81);
  }
  StereoCamera cam_;
  cv::Mat texture_;
};

TEST_F(FrontendPlane, ExtractGivesFeaturesWithDepth) {
  const Frontend frontend(cam_, FrontendOptions());
  StageTimes times;
  const StereoFeatures sf = frontend.Extract(RenderPlane(cam_, texture_, 0.0, 0), &times);
  ASSERT_GT(sf.size(), 500u);
  EXPECT_LE(static_cast<int>(sf.size()), frontend.options().features.max_features);
  EXPECT_GT(sf.CountWithDepth(), static_cast<int>(sf.size()) / 2);
  std::vector<double> depth_error;
  for (size_t i = 0; i < sf.size(); ++i) {
    if (sf.HasDepth(i)) depth_error.push_back(std::abs(sf.points[i].z() - kDepth));
  }
  EXPECT_LT(test::Median(depth_error), 0.05 * kDepth);
  // 10 m = 20 baselines: trusted.
  int trusted = 0;
  for (size_t i = 0; i < sf.size(); ++i) trusted += sf.HasDepth(i) && sf.trusted[i];
  EXPECT_GT(trusted, sf.CountWithDepth() * 9 / 10);
  EXPECT_EQ(times.samples().count("detect"), 1u);
  EXPECT_EQ(times.samples().count("stereo"), 1u);

  // One thread gives the identical result.
  FrontendOptions serial;
  serial.threads = 1;
  const StereoFeatures one = Frontend(cam_, serial).Extract(RenderPlane(cam_, texture_, 0.0, 0));
  ASSERT_EQ(one.size(), sf.size());
  EXPECT_EQ(one.u_right, sf.u_right);
  EXPECT_EQ(cv::norm(one.left.descriptors, sf.left.descriptors, cv::NORM_INF), 0.0);
}

struct TrackCase {
  MotionEstimator estimator;
  double tx;  // metres; 0.2 m is a 10 px shift, 0.8 m is 40 px (beyond the narrow search)
  int min_guided_matches;
};

class FrontendTrack : public FrontendPlane, public ::testing::WithParamInterface<TrackCase> {};

TEST_P(FrontendTrack, RecoversTranslation) {
  const TrackCase tc = GetParam();
  FrontendOptions o;
  o.motion.estimator = tc.estimator;
  o.association.min_guided_matches = tc.min_guided_matches;
  const Frontend frontend(cam_, o);
  const StereoFeatures a = frontend.Extract(RenderPlane(cam_, texture_, 0.0, 0));
  const StereoFeatures b = frontend.Extract(RenderPlane(cam_, texture_, tc.tx, 1));
  const std::vector<MapPoint> map = MapFromFrame(a);
  ASSERT_GT(map.size(), 300u);
  StageTimes times;
  const TrackingResult r = frontend.Track(b, map, Pose::Identity(), 7, &times);
  ASSERT_TRUE(r.ok) << r.failure;
  EXPECT_EQ(times.samples().count("associate"), 1u);
  EXPECT_EQ(times.samples().count("pose"), 1u);
  // T_c_w of a camera at x = tx: points move by -tx.
  const Eigen::Vector3d t = r.T_c_w.translation();
  EXPECT_NEAR(t.x(), -tc.tx, 0.03);
  EXPECT_NEAR(t.y(), 0.0, 0.03);
  EXPECT_NEAR(t.z(), 0.0, 0.05);
  EXPECT_LT(test::RotationErrorDeg(r.T_c_w, Pose::Identity()), 0.2);
  EXPECT_GT(r.inlier_matches.size(), 100u);
  EXPECT_LE(r.consistent, r.candidates);
  // Inlier matches join the same physical point: the map point's column moved by fx tx / Z.
  int right_place = 0;
  for (const Match& m : r.inlier_matches) {
    const double u_map = cam_.Project(map[m.first].p_w).x();
    const double u_cur = b.left.keypoints[m.second].pt.x;
    right_place += std::abs(u_map - cam_.fx * tc.tx / kDepth - u_cur) < 2.0;
  }
  EXPECT_GT(right_place, static_cast<int>(r.inlier_matches.size()) * 95 / 100);
}

INSTANTIATE_TEST_SUITE_P(EstimatorsAndMotions, FrontendTrack,
                         // At 0.8 m the narrow search (15 px * 1.2^octave) only reaches
                         // octaves >= 6; with a threshold of 40 guided matches those ~90
                         // coarse matches are accepted without widening and give a ~10 cm /
                         // 0.6 deg pose. 200 (the default) forces the wide search.
                         ::testing::Values(TrackCase{MotionEstimator::kPnp, 0.2, 40},
                                           TrackCase{MotionEstimator::kAlignment, 0.2, 40},
                                           TrackCase{MotionEstimator::kPnp, 0.8, 200}),
                         [](const ::testing::TestParamInfo<TrackCase>& info) {
                           return std::string(ToName(info.param.estimator)) + "_" +
                                  std::to_string(static_cast<int>(info.param.tx * 100)) + "cm";
                         });

TEST_F(FrontendPlane, RematchWithTheEstimatedPoseRecoversTheMissedMatches) {
  // The prediction is 0.5 m (25 px) off, beyond the narrow search on the fine octaves; with
  // only 40 guided matches asked for, the coarse-octave matches are accepted without widening.
  // The second search around the estimated pose then finds the fine-octave matches too.
  FrontendOptions with;
  with.association.min_guided_matches = 40;
  FrontendOptions without = with;
  without.association.rematch_radius_px = 0.0;
  const double tx = 0.5;
  const Frontend frontend(cam_, with);
  const StereoFeatures a = frontend.Extract(RenderPlane(cam_, texture_, 0.0, 0));
  const StereoFeatures b = frontend.Extract(RenderPlane(cam_, texture_, tx, 1));
  const std::vector<MapPoint> map = MapFromFrame(a);
  const TrackingResult r = frontend.Track(b, map, Pose::Identity(), 7);
  const TrackingResult r0 = Frontend(cam_, without).Track(b, map, Pose::Identity(), 7);
  ASSERT_TRUE(r.ok) << r.failure;
  ASSERT_TRUE(r0.ok) << r0.failure;
  auto octaves = [&](const TrackingResult& t) {
    std::set<int> o;
    for (const Match& m : t.inlier_matches) o.insert(b.left.keypoints[m.second].octave);
    return o;
  };
  EXPECT_GT(r.inlier_matches.size(), 2 * r0.inlier_matches.size());
  EXPECT_EQ(*octaves(r).begin(), 0);
  EXPECT_GT(*octaves(r0).begin(), 0);
  EXPECT_NEAR(r.T_c_w.translation().x(), -tx, 0.005);
  EXPECT_LT(test::RotationErrorDeg(r.T_c_w, Pose::Identity()), 0.2);
}

TEST_F(FrontendPlane, TrackFailsWithoutMap) {
  const Frontend frontend(cam_, FrontendOptions());
  const StereoFeatures b = frontend.Extract(RenderPlane(cam_, texture_, 0.2, 1));
  const TrackingResult r = frontend.Track(b, {}, Pose::Identity(), 1);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.candidates, 0);
  EXPECT_NE(r.failure.find("too few matches"), std::string::npos) << r.failure;
}

TEST_F(FrontendPlane, TrackIsDeterministic) {
  const Frontend frontend(cam_, FrontendOptions());
  const StereoFeatures a = frontend.Extract(RenderPlane(cam_, texture_, 0.0, 0));
  const StereoFeatures b = frontend.Extract(RenderPlane(cam_, texture_, 0.2, 1));
  const auto map = MapFromFrame(a);
  const TrackingResult r1 = frontend.Track(b, map, Pose::Identity(), 3);
  const TrackingResult r2 = frontend.Track(b, map, Pose::Identity(), 3);
  ASSERT_TRUE(r1.ok);
  EXPECT_EQ(r1.T_c_w.matrix(), r2.T_c_w.matrix());
  EXPECT_EQ(r1.inlier_matches, r2.inlier_matches);
}

// Validate() names the bad field (the key bound to it is checked in odometry_config_test.cc).
TEST(FrontendOptions, ValidateNamesTheField) {
  const StereoCamera cam = test::MakeCamera();
  FrontendOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.threads = 3;
  EXPECT_THROW(Frontend(cam, o), OptionError);  // the constructor validates
  try {
    o.Validate();
    ADD_FAILURE() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &o.threads) << e.what();
    EXPECT_STREQ(e.what(), "must be 1 or 2");
  }
  o = FrontendOptions();
  o.association.wide_search_radius_px = 5.0;  // below the narrow radius
  try {
    o.Validate();
    ADD_FAILURE() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &o.association.wide_search_radius_px);
    EXPECT_EQ(e.other(), &o.association.search_radius_px);
  }
}

TEST(Frontend, SigmaGrowsWithOctave) {
  const Frontend frontend(test::MakeCamera(), FrontendOptions());
  EXPECT_DOUBLE_EQ(frontend.Sigma(0), 1.0);
  EXPECT_NEAR(frontend.Sigma(3), std::pow(1.2, 3), 1e-12);
  EXPECT_DOUBLE_EQ(frontend.Sigma(-1), 1.0);
}

}  // namespace
}  // namespace stereovo
