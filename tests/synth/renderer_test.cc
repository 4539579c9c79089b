#include "synth/renderer.h"

#include <cmath>
#include <cstdio>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/calib3d.hpp>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"
#include "synth/options.h"
#include "synth/pixel_rays.h"
#include "synth/synthetic_rig.h"
#include "synth/trajectory.h"
#include "synth/world.h"
#include "synthetic_config_error.h"

namespace stereovo {
namespace {

StereoCamera KittiLikeCamera() { return SyntheticSequenceOptions::DefaultCamera(); }

// A wall of test texture: the box's -w face lies in the plane through `front` with normal
// (-sin yaw, 0, cos yaw) pointing at the camera.
ScenePrimitive Wall(const Eigen::Vector3d& front, double yaw, uint32_t seed) {
  const Eigen::Vector3d w(-std::sin(yaw), 0.0, std::cos(yaw));
  return ScenePrimitive::Box(front + 0.05 * w, {30.0, 15.0, 0.05}, yaw, Material::kTestPattern,
                             0.5f, seed);
}

SyntheticWorld WallWorld(std::vector<ScenePrimitive> prims) {
  GroundSpec no_ground;
  no_ground.enabled = false;
  return SyntheticWorld::FromPrimitives(std::move(prims), no_ground, 7);
}

double Ncc(const cv::Mat& a, int ua, const cv::Mat& b, int ub, int v, int r) {
  double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
  int n = 0;
  for (int dv = -r; dv <= r; ++dv) {
    for (int du = -r; du <= r; ++du) {
      const double x = a.at<uint8_t>(v + dv, ua + du), y = b.at<uint8_t>(v + dv, ub + du);
      sa += x;
      sb += y;
      saa += x * x;
      sbb += y * y;
      sab += x * y;
      ++n;
    }
  }
  const double va = saa - sa * sa / n, vb = sbb - sb * sb / n;
  return (sab - sa * sb / n) / std::sqrt(std::max(va * vb, 1e-12));
}

// Disparity of left pixel (u, v) by NCC along the row with a parabola through the best score.
double MatchDisparity(const StereoImages& im, int u, int v, int max_disparity) {
  const int r = 6;
  std::vector<double> score(max_disparity + 1, -2.0);
  int best = 0;
  for (int d = 0; d <= max_disparity && u - d - r >= 0; ++d) {
    score[d] = Ncc(im.left, u, im.right, u - d, v, r);
    if (score[d] > score[best]) best = d;
  }
  if (best == 0 || best == max_disparity || score[best + 1] < -1.5) return best;
  const double a = score[best - 1], b = score[best], c = score[best + 1];
  const double den = a - 2 * b + c;
  return best + (den < 0 ? 0.5 * (a - c) / den : 0.0);
}

TEST(SyntheticRenderer, FrontoParallelWallDisparityAndDepth) {
  const StereoCamera cam = KittiLikeCamera();
  const double z = 10.0;
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, z}, 0.0, 3)});
  const Pose I = Pose::Identity();
  const StereoImages im = RenderStereoPair(world, cam, I, 0);
  ASSERT_EQ(im.left.type(), CV_8UC1);
  ASSERT_EQ(im.left.cols, cam.width);
  ASSERT_EQ(im.left.rows, cam.height);
  const double expected = cam.fx * cam.baseline / z;
  for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.3, -0.2, z), Eigen::Vector3d(-2.0, 1.0, z),
                                   Eigen::Vector3d(3.0, 0.4, z)}) {
    const Eigen::Vector2d uv = cam.Project(p);
    const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
    EXPECT_NEAR(RenderDepth(world, cam, I, u, v, 0), z, 1e-9);
    EXPECT_NEAR(MatchDisparity(im, u, v, 80), expected, 0.5) << "at " << u << ", " << v;
  }
}

TEST(SyntheticRenderer, SlantedPlaneDisparityAndDepth) {
  const StereoCamera cam = KittiLikeCamera();
  const double yaw = 0.5;  // about 29 degrees
  const Eigen::Vector3d front(0.0, 0.0, 12.0);
  const SyntheticWorld world = WallWorld({Wall(front, yaw, 4)});
  const Eigen::Vector3d n(-std::sin(yaw), 0.0, std::cos(yaw));
  const Pose I = Pose::Identity();
  const StereoImages im = RenderStereoPair(world, cam, I, 0);
  for (int u : {450, 600, 750}) {
    const int v = 200;
    const Eigen::Vector3d ray((u - cam.cx) / cam.fx, (v - cam.cy) / cam.fy, 1.0);
    const double depth = front.dot(n) / ray.dot(n);  // plane n . p = n . front
    EXPECT_NEAR(RenderDepth(world, cam, I, u, v, 0), depth, 1e-9);
    EXPECT_NEAR(MatchDisparity(im, u, v, 80), cam.fx * cam.baseline / depth, 0.5)
        << "at " << u << ", " << v;
  }
}

TEST(SyntheticRenderer, BoxOccludesWall) {
  const StereoCamera cam = KittiLikeCamera();
  ScenePrimitive box =
      ScenePrimitive::Box({0.0, 0.0, 6.0}, {0.5, 0.5, 0.5}, 0.0, Material::kTestPattern, 0.5f, 9);
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, 10.0}, 0.0, 3), box});
  const Pose I = Pose::Identity();
  const Eigen::Vector2d on_box = cam.Project({0.2, 0.1, 5.5});
  const Eigen::Vector2d beside = cam.Project({1.5, 0.1, 10.0});
  EXPECT_NEAR(RenderDepth(world, cam, I, on_box.x(), on_box.y(), 0), 5.5, 1e-9);
  EXPECT_NEAR(RenderDepth(world, cam, I, beside.x(), beside.y(), 0), 10.0, 1e-9);
  const StereoImages im = RenderStereoPair(world, cam, I, 0);
  const int u = static_cast<int>(std::lround(on_box.x())),
            v = static_cast<int>(std::lround(on_box.y()));
  EXPECT_NEAR(MatchDisparity(im, u, v, 100), cam.fx * cam.baseline / 5.5, 0.5);
  // Sky above the wall is at infinity.
  GroundSpec no_ground;
  no_ground.enabled = false;
  const SyntheticWorld empty = SyntheticWorld::FromPrimitives({}, no_ground, 1);
  EXPECT_TRUE(std::isinf(RenderDepth(empty, cam, I, 600, 50, 0)));
}

TEST(SyntheticRenderer, GroundDepthIsThePlaneBelowTheCamera) {
  const StereoCamera cam = KittiLikeCamera();
  const SyntheticWorld world = SyntheticWorld::FromPrimitives({}, GroundSpec{}, 1);
  for (int v : {250, 300, 370}) {
    // Ground plane y = 1.65: depth z = 1.65 fy / (v - cy).
    EXPECT_NEAR(RenderDepth(world, cam, Pose::Identity(), 600, v, 0), 1.65 * cam.fy / (v - cam.cy),
                1e-9);
  }
}

StereoCamera SmallCamera() {
  StereoCamera cam;
  cam.fx = cam.fy = 200.0;
  cam.cx = 160.0;
  cam.cy = 60.0;
  cam.baseline = 0.54;
  cam.width = 320;
  cam.height = 120;
  return cam;
}

bool Same(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::countNonZero(a != b) == 0;
}

TEST(SyntheticRenderer, DeterministicForSeedAndThreadCount) {
  const std::vector<Pose> path = GenerateSyntheticTrajectory(30, 5);
  SyntheticWorldOptions wo;
  wo.seed = 5;
  wo.moving_objects = 3;
  const SyntheticWorld a = SyntheticWorld::AlongPath(path, wo);
  const SyntheticWorld b = SyntheticWorld::AlongPath(path, wo);
  wo.seed = 6;
  const SyntheticWorld c = SyntheticWorld::AlongPath(path, wo);
  SyntheticImageOptions one, three;
  one.threads = 1;
  three.threads = 3;
  const StereoCamera cam = SmallCamera();
  const StereoImages ia = RenderStereoPair(a, cam, path[10], 10, one);
  const StereoImages ib = RenderStereoPair(b, cam, path[10], 10, three);
  const StereoImages ic = RenderStereoPair(c, cam, path[10], 10, one);
  EXPECT_TRUE(Same(ia.left, ib.left));
  EXPECT_TRUE(Same(ia.right, ib.right));
  EXPECT_FALSE(Same(ia.left, ic.left));
  EXPECT_FALSE(Same(ia.left, ia.right));
  // The noise differs from frame to frame even for the same pose.
  const StereoImages other_frame = RenderStereoPair(a, cam, path[10], 11, one);
  EXPECT_FALSE(Same(ia.left, other_frame.left));
  // Motion blur averages sub-frames and stays deterministic.
  SyntheticImageOptions blur = one;
  blur.motion_blur = true;
  const StereoImages b1 = RenderStereoPair(a, cam, path[10], 10, blur, &path[9]);
  blur.threads = 2;
  const StereoImages b2 = RenderStereoPair(a, cam, path[10], 10, blur, &path[9]);
  EXPECT_TRUE(Same(b1.left, b2.left));
  EXPECT_FALSE(Same(b1.left, ia.left));
}

// A right principal point moved by an integer number of pixels shifts the noise-free right
// image by exactly that many columns (rows for cy), and leaves the left image as it was.
// Images without pixel noise or exposure drift.
SyntheticImageOptions Noiseless() {
  SyntheticImageOptions clean;
  clean.noise_sigma = 0.0;
  clean.exposure_jitter = 0.0;
  return clean;
}

// A test-pattern wall 10 m ahead of the KITTI-like camera at the origin, and its exact pair.
class WallAt10m : public ::testing::Test {
 protected:
  const StereoCamera cam = KittiLikeCamera();
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, 10.0}, 0.0, 3)});
  const SyntheticImageOptions clean = Noiseless();
  const Pose I = Pose::Identity();
  const StereoImages exact = RenderStereoPair(world, cam, I, 0, clean);
};

TEST_F(WallAt10m, RightCameraErrorsShiftTheRightImage) {
  RightCameraError error;
  error.cx_offset_px = 2.0;
  error.cy_offset_px = -1.0;
  const StereoImages off = RenderStereoPair(world, cam, I, 0, clean, nullptr, error);
  EXPECT_EQ(cv::norm(off.left, exact.left, cv::NORM_INF), 0.0);
  // off(u + 2, v - 1) == exact(u, v)
  const cv::Rect inner(10, 10, cam.width - 20, cam.height - 20);
  const cv::Mat shifted = off.right(inner + cv::Point(2, -1));
  EXPECT_EQ(cv::norm(shifted, exact.right(inner), cv::NORM_INF), 0.0);
  // A measured disparity 2 px too small.
  const Eigen::Vector2d uv = cam.Project(Eigen::Vector3d(0.3, 0.0, 10.0));
  const int u = static_cast<int>(std::lround(uv.x())), v = static_cast<int>(std::lround(uv.y()));
  RightCameraError cx_only;
  cx_only.cx_offset_px = 2.0;
  const StereoImages cx_off = RenderStereoPair(world, cam, I, 0, clean, nullptr, cx_only);
  EXPECT_NEAR(MatchDisparity(cx_off, u, v, 80), cam.fx * cam.baseline / 10.0 - 2.0, 0.5);
}

// A field bends the right image's columns: on a wall at 10 m, the disparity at left pixel (u, v)
// reads larger than the exact render's by rows y^2 - columns x^2 at the right pixel; the left
// image (now through tabulated pinhole rays) is the same picture.
TEST_F(WallAt10m, RightCameraFieldBendsTheRightColumns) {
  RightCameraError error;
  error.field_rows_px = 2.0;
  error.field_columns_px = 1.5;
  EXPECT_TRUE(error.HasField());
  EXPECT_FALSE(error.IsExact());
  const StereoImages bent = RenderStereoPair(world, cam, I, 0, clean, nullptr, error);
  const FieldPairRays rays(cam, error);
  const StereoImages again =
      RenderStereoPair(world, cam, I, 0, clean, nullptr, error, nullptr, &rays);
  EXPECT_EQ(cv::norm(again.right, bent.right, cv::NORM_INF), 0.0);
  EXPECT_LE(cv::norm(bent.left, exact.left, cv::NORM_INF), 1.0);
  const double d = cam.fx * cam.baseline / 10.0;
  for (const double x : {-0.8, -0.4, 0.0, 0.4, 0.8}) {
    for (const double y : {-0.75, 0.0, 0.75}) {
      const int u = static_cast<int>(std::lround(cam.cx + x * 0.5 * cam.width));
      const int v = static_cast<int>(std::lround(cam.cy + y * 0.5 * cam.height));
      const double xr = (u - d - cam.cx) / (0.5 * cam.width);
      const double yr = (v - cam.cy) / (0.5 * cam.height);
      const double predicted = 2.0 * yr * yr - 1.5 * xr * xr;
      const double measured = MatchDisparity(bent, u, v, 80) - MatchDisparity(exact, u, v, 80);
      EXPECT_NEAR(measured, predicted, 0.15) << "x " << x << " y " << y;
    }
  }
  // Antialiasing cannot bend the rays.
  SyntheticImageOptions smooth = clean;
  smooth.antialias_samples = 3;
  EXPECT_EQ(
      test::OptionErrorField([&] { RenderStereoPair(world, cam, I, 0, smooth, nullptr, error); }),
      &smooth.antialias_samples);
  RightCameraError wild;
  wild.field_columns_px = 60.0;
  EXPECT_EQ(test::OptionErrorField([&] { wild.Validate(cam); }), &wild.field_columns_px);
}

TEST(SyntheticRenderer, RightCameraErrorPoseAndValidation) {
  const StereoCamera cam = KittiLikeCamera();
  RightCameraError error;
  EXPECT_TRUE(error.IsExact());
  EXPECT_TRUE(
      error.RenderedLeftToRight(cam).isApprox(Pose(Eigen::Translation3d(cam.baseline, 0.0, 0.0))));
  error.baseline_error_m = 0.01;
  error.rotation_x_deg = 0.1;
  EXPECT_FALSE(error.IsExact());
  const Pose T = error.RenderedLeftToRight(cam);
  EXPECT_NEAR(T.translation().x(), cam.baseline + 0.01, 1e-12);
  EXPECT_NEAR(Eigen::AngleAxisd(T.linear()).angle(), 0.1 * M_PI / 180.0, 1e-12);
  EXPECT_NEAR(error.RenderedIntrinsics(cam).cx, cam.cx, 0.0);
  for (auto bad : {+[](RightCameraError* e) { e->cx_offset_px = 80.0; },
                   +[](RightCameraError* e) { e->rotation_z_deg = 6.0; },
                   +[](RightCameraError* e) { e->baseline_error_m = -0.5; }}) {
    RightCameraError e;
    bad(&e);
    EXPECT_THROW(e.Validate(cam), InputError);
  }
}

// A rig turning right on the spot at `yaw_rate` rad/s (about the down axis), frames 0.1 s apart.
std::vector<Pose> YawingPath(int frames, double yaw_rate) {
  std::vector<Pose> path;
  for (int i = 0; i < frames; ++i) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(yaw_rate * 0.1 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    path.push_back(T);
  }
  return path;
}

// KITTI's focal length in a small image.
StereoCamera NarrowKittiCamera() {
  StereoCamera cam = KittiLikeCamera();
  cam.width = 320;
  cam.height = 120;
  cam.cx = 160.0;
  cam.cy = 60.0;
  return cam;
}

RightCameraError TimeOffset(double ms) {
  RightCameraError e;
  e.time_offset_ms = ms;
  return e;
}

// With a time offset the right image is the one taken from the rig at that time (the left
// camera's pose interpolated along the path, composed with the left-to-right transform); the
// left image, and everything at offset 0, is as without one.
TEST(SyntheticRenderer, TimeOffsetRendersTheRightImageFromTheRigAtThatTime) {
  const StereoCamera cam = NarrowKittiCamera();
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, 10.0}, 0.0, 3)});
  const std::vector<Pose> path = YawingPath(3, 0.46);
  const RightCameraError late = TimeOffset(3.0);
  const Pose then = late.LeftPoseAtRightImage(path, 1, 0.1);
  const StereoImages exact = RenderStereoPair(world, cam, path[1], 1);
  const StereoImages offset = RenderStereoPair(world, cam, path[1], 1, {}, nullptr, late, &then);
  const StereoImages from_then = RenderStereoPair(world, cam, then, 1);
  EXPECT_TRUE(Same(offset.left, exact.left));
  EXPECT_TRUE(Same(offset.right, from_then.right));
  EXPECT_FALSE(Same(offset.right, exact.right));
  // Other errors compose with it: the right camera is the rendered one, placed at that time.
  RightCameraError late_and_off = late;
  late_and_off.cx_offset_px = 1.5;
  late_and_off.baseline_error_m = 0.02;
  RightCameraError only_off = late_and_off;
  only_off.time_offset_ms = 0.0;
  EXPECT_TRUE(Same(RenderStereoPair(world, cam, path[1], 1, {}, nullptr, late_and_off, &then).right,
                   RenderStereoPair(world, cam, then, 1, {}, nullptr, only_off).right));
  // At offset 0 the pose given is not used.
  EXPECT_TRUE(
      Same(RenderStereoPair(world, cam, path[1], 1, {}, nullptr, {}, &then).right, exact.right));
  // The renderer needs the pose at the right image's time.
  EXPECT_THROW(RenderStereoPair(world, cam, path[1], 1, {}, nullptr, late), InputError);
}

// The mean column shift d of `moved` against `reference` (moved(u + d, v) ~ reference(u, v)) over
// patches around the principal point, by NCC with a parabola through the best score.
double MeanColumnShift(const cv::Mat& reference, const cv::Mat& moved, const StereoCamera& cam) {
  constexpr int kRadius = 7, kSearch = 4;
  double sum = 0.0;
  int patches = 0;
  for (int v = static_cast<int>(cam.cy) - 30; v <= cam.cy + 30; v += 15) {
    for (int u = static_cast<int>(cam.cx) - 60; u <= cam.cx + 60; u += 15) {
      double score[2 * kSearch + 1];
      int best = 0;
      for (int k = 0; k <= 2 * kSearch; ++k) {
        score[k] = Ncc(reference, u, moved, u + k - kSearch, v, kRadius);
        if (score[k] > score[best]) best = k;
      }
      EXPECT_GT(best, 0);
      EXPECT_LT(best, 2 * kSearch);
      if (best == 0 || best == 2 * kSearch) continue;
      const double a = score[best - 1], b = score[best], c = score[best + 1];
      const double den = a - 2 * b + c;
      sum += best - kSearch + (den < 0 ? 0.5 * (a - c) / den : 0.0);
      ++patches;
    }
  }
  return patches > 0 ? sum / patches : std::nan("");
}

// Turning right at 0.46 rad/s (KITTI 01's sharpest turn), a right image taken T later is shifted
// left by about fx * yaw rate * T (0.33 px per ms at KITTI's focal length).
TEST(SyntheticRenderer, TimeOffsetShiftsTheRightImageByFocalTimesYawRateTimesOffset) {
  const StereoCamera cam = NarrowKittiCamera();
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, 10.0}, 0.0, 3)});
  const double yaw_rate = 0.46;
  const std::vector<Pose> path = YawingPath(3, yaw_rate);
  SyntheticImageOptions clean;
  clean.noise_sigma = 0.0;
  clean.exposure_jitter = 0.0;
  const cv::Mat at_left_time = RenderStereoPair(world, cam, path[1], 1, clean).right;
  EXPECT_NEAR(MeanColumnShift(at_left_time, at_left_time, cam), 0.0, 0.01);
  for (const double ms : {1.0, 3.0, 5.0, -3.0}) {
    const RightCameraError late = TimeOffset(ms);
    const Pose then = late.LeftPoseAtRightImage(path, 1, 0.1);
    const cv::Mat right =
        RenderStereoPair(world, cam, path[1], 1, clean, nullptr, late, &then).right;
    const double predicted = -cam.fx * yaw_rate * 1e-3 * ms;
    const double measured = MeanColumnShift(at_left_time, right, cam);
    std::printf("time offset %+g ms: predicted %+.3f px, measured %+.3f px\n", ms, predicted,
                measured);
    EXPECT_NEAR(measured, predicted, 0.05 + 0.05 * std::abs(predicted)) << ms << " ms";
  }
}

TEST(SyntheticRenderer, NoiseAndGainKnobs) {
  const StereoCamera cam = KittiLikeCamera();
  const SyntheticWorld world = WallWorld({Wall({0.0, 0.0, 10.0}, 0.0, 3)});
  SyntheticImageOptions clean;
  clean.noise_sigma = 0.0;
  clean.gain_mismatch = 0.0;
  clean.exposure_jitter = 0.0;
  SyntheticImageOptions noisy = clean;
  noisy.noise_sigma = 4.0;
  const StereoImages a = RenderStereoPair(world, cam, Pose::Identity(), 0, clean);
  const StereoImages b = RenderStereoPair(world, cam, Pose::Identity(), 0, noisy);
  cv::Mat diff;
  cv::subtract(b.left, a.left, diff, cv::noArray(), CV_32F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(diff, mean, stddev);
  EXPECT_NEAR(stddev[0], 4.0, 0.4);
  EXPECT_NEAR(mean[0], 0.0, 0.2);
  SyntheticImageOptions mismatch = clean;
  mismatch.gain_mismatch = 0.1;
  const StereoImages c = RenderStereoPair(world, cam, Pose::Identity(), 0, mismatch);
  EXPECT_GT(cv::mean(c.right)[0], 1.05 * cv::mean(c.left)[0]);
  // Three rays across each pixel: the same picture, its edges averaged over the pixel.
  SyntheticImageOptions smooth = clean;
  smooth.antialias_samples = 3;
  const StereoImages aa = RenderStereoPair(world, cam, Pose::Identity(), 0, smooth);
  const StereoImages one = RenderStereoPair(world, cam, Pose::Identity(), 0, clean);
  ASSERT_EQ(aa.left.size(), one.left.size());
  EXPECT_NEAR(cv::mean(aa.left)[0], cv::mean(one.left)[0], 0.02 * cv::mean(one.left)[0] + 0.5);
  EXPECT_GT(cv::norm(aa.left, one.left, cv::NORM_L1), 0.0);
  SyntheticImageOptions bad;
  bad.antialias_samples = 0;
  EXPECT_THROW(RenderStereoPair(world, cam, Pose::Identity(), 0, bad), InputError);
  bad.antialias_samples = 1;
  bad.noise_sigma = -1.0;
  EXPECT_EQ(test::OptionErrorField([&] { RenderStereoPair(world, cam, Pose::Identity(), 0, bad); }),
            &bad.noise_sigma);
  SyntheticSequenceOptions options;
  options.image = bad;
  const std::string message = test::SyntheticOptionsError(options);
  EXPECT_NE(message.find("synth.noise_sigma"), std::string::npos) << message;
}

// A textured room around the camera looking along +z: walls 3 to 6 m away, ceiling and floor.
SyntheticWorld RoomWorld() {
  auto slab = [](double y, uint32_t seed) {
    return ScenePrimitive::Box({0.0, y, 0.0}, {30.0, 0.05, 30.0}, 0.0, Material::kTestPattern, 0.5f,
                               seed);
  };
  return WallWorld({Wall({0.0, 0.0, 6.0}, 0.0, 11), Wall({-3.0, 0.0, 0.0}, 0.5 * M_PI, 12),
                    Wall({3.5, 0.0, 0.0}, -0.5 * M_PI, 13), slab(-3.05, 14), slab(2.05, 15)});
}

double MeanAbsDifference(const cv::Mat& a, const cv::Mat& b, const cv::Mat& mask) {
  cv::Mat diff;
  cv::absdiff(a, b, diff);
  return cv::mean(diff, mask)[0];
}

// What cv::undistort (the remap that rectification does) makes of the distorted render is the
// pinhole render of the same camera: the pixels see the rays the coefficients say.
TEST(SyntheticRenderer, UndistortingTheRadtanRenderGivesThePinholeRender) {
  const SyntheticWorld world = RoomWorld();
  const RadtanCamera c = SyntheticRig::EurocLike().cam0;
  const Pose T = Pose::Identity();
  const cv::Mat distorted = RenderRadiance(world, PixelRays(c), T, 0, 2);
  const cv::Mat pinhole = RenderRadiance(world, PixelRays(c.WithoutDistortion()), T, 0, 2);
  const cv::Mat K = (cv::Mat_<double>(3, 3) << c.fx, 0.0, c.cx, 0.0, c.fy, c.cy, 0.0, 0.0, 1.0);
  auto coefficients = [&](double k1) {
    return cv::Mat((cv::Mat_<double>(1, 4) << k1, c.k2, c.p1, c.p2));
  };
  auto undistorted = [&](double k1) {
    cv::Mat out;
    cv::undistort(distorted, out, K, coefficients(k1));
    return out;
  };
  // The pinhole pixels whose rays the distorted image holds, away from object edges.
  cv::Mat valid;
  cv::undistort(cv::Mat(distorted.size(), CV_32F, cv::Scalar(1.0f)), valid, K, coefficients(c.k1));
  cv::Mat mask = valid > 0.999f;
  cv::erode(mask, mask, cv::Mat::ones(5, 5, CV_8U));
  ASSERT_GT(cv::countNonZero(mask), distorted.total() / 2);
  cv::Scalar mean, texture;
  cv::meanStdDev(pinhole, mean, texture, mask);
  const double right = MeanAbsDifference(undistorted(c.k1), pinhole, mask);
  const double wrong = MeanAbsDifference(undistorted(c.k1 + 0.02), pinhole, mask);
  const double none = MeanAbsDifference(distorted, pinhole, mask);
  EXPECT_LT(right, 0.1 * texture[0]) << right << " vs texture " << texture[0];
  EXPECT_GT(wrong, 2.0 * right);
  EXPECT_GT(none, 4.0 * right);
}

// The centre of a small bright ball on a dark wall near pixel `uv` (mask centroid).
Eigen::Vector2d BlobCentre(const cv::Mat& image, const Eigen::Vector2d& uv) {
  double su = 0, sv = 0, n = 0;
  for (int v = static_cast<int>(uv.y()) - 14; v <= static_cast<int>(uv.y()) + 14; ++v) {
    for (int u = static_cast<int>(uv.x()) - 14; u <= static_cast<int>(uv.x()) + 14; ++u) {
      if (u < 0 || v < 0 || u >= image.cols || v >= image.rows) continue;
      if (image.at<uint8_t>(v, u) > 40) {
        su += u;
        sv += v;
        n += 1;
      }
    }
  }
  return n > 0 ? Eigen::Vector2d(su / n, sv / n) : Eigen::Vector2d(-1e9, -1e9);
}

// Balls seen at chosen pixels of both raw cameras of the rig, corners included, appear there:
// RenderRigPair puts cam1 at T_w_cam0 * T_cam0_cam1 and both project with their distortion.
TEST(SyntheticRenderer, RigPairProjectsWorldPointsThroughTheDistortion) {
  const SyntheticRig rig = SyntheticRig::EurocLike();
  const Pose T_w_cam0 = Pose::Identity();
  const Pose T_w_cam1 = T_w_cam0 * rig.T_cam0_cam1();
  std::vector<ScenePrimitive> prims = {
      ScenePrimitive::Box({0.0, 0.0, 4.0}, {20.0, 20.0, 0.05}, 0.0, Material::kMetal, 0.02f, 1)};
  struct Target {
    int cam;
    Eigen::Vector2d uv;
    Eigen::Vector3d world;
  };
  std::vector<Target> targets;
  for (int cam : {0, 1}) {
    const RadtanCamera& c = cam == 0 ? rig.cam0 : rig.cam1;
    const Pose& T = cam == 0 ? T_w_cam0 : T_w_cam1;
    // Apart from where the other camera's balls appear (about 20 px along the rows).
    const std::vector<Eigen::Vector2d> pixels =
        cam == 0 ? std::vector<Eigen::Vector2d>{{40.3, 30.6},
                                                {710.5, 455.2},
                                                {700.8, 35.4},
                                                {45.1, 440.7},
                                                {380.4, 250.5}}
                 : std::vector<Eigen::Vector2d>{
                       {90.6, 90.2}, {660.3, 400.9}, {650.5, 90.5}, {95.8, 390.1}, {420.2, 200.7}};
    for (const Eigen::Vector2d& uv : pixels) {
      Eigen::Vector2d xy;
      ASSERT_TRUE(c.Undistort(uv.x(), uv.y(), &xy));
      const Eigen::Vector3d p = T * Eigen::Vector3d(2.5 * xy.x(), 2.5 * xy.y(), 2.5);
      targets.push_back({cam, uv, p});
      prims.push_back(ScenePrimitive::Sphere(p, 0.025, Material::kMetal, 1.0f, 2));
    }
  }
  const SyntheticWorld world = WallWorld(prims);
  SyntheticImageOptions clean;
  clean.noise_sigma = 0.0;
  clean.exposure_jitter = 0.0;
  clean.gain_mismatch = 0.0;
  const StereoImages im = RenderRigPair(world, PixelRays(rig.cam0), PixelRays(rig.cam1),
                                        rig.T_cam0_cam1(), T_w_cam0, 0, clean);
  for (const Target& t : targets) {
    const cv::Mat& image = t.cam == 0 ? im.left : im.right;
    const RadtanCamera& c = t.cam == 0 ? rig.cam0 : rig.cam1;
    const Pose& T = t.cam == 0 ? T_w_cam0 : T_w_cam1;
    const Eigen::Vector2d projected = c.Project(T.inverse() * t.world);
    EXPECT_NEAR((projected - t.uv).norm(), 0.0, 1e-9);
    const Eigen::Vector2d found = BlobCentre(image, t.uv);
    EXPECT_LT((found - t.uv).norm(), 0.3)
        << "cam" << t.cam << " at " << t.uv.transpose() << ": found " << found.transpose();
    // A pinhole camera would put the corner balls tens of pixels further out.
    const Eigen::Vector3d p = T.inverse() * t.world;
    const Eigen::Vector2d pinhole(c.fx * p.x() / p.z() + c.cx, c.fy * p.y() / p.z() + c.cy);
    if (std::abs(t.uv.x() - c.cx) > 250) {
      EXPECT_GT((pinhole - t.uv).norm(), 20.0);
    }
  }
  // The depth along a distorted pixel's ray.
  const Eigen::Vector2d corner(3.0, 4.0);
  Eigen::Vector2d xy;
  ASSERT_TRUE(rig.cam0.Undistort(corner.x(), corner.y(), &xy));
  EXPECT_NEAR(RenderDepth(world, rig.cam0, T_w_cam0, corner.x(), corner.y(), 0), 3.95, 1e-9);
}

}  // namespace
}  // namespace stereovo
