#include "core/synth/renderer.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "core/synth/options.h"
#include "core/synth/trajectory.h"
#include "core/synth/world.h"
#include "core/util/error.h"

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
  SyntheticImageOptions bad;
  bad.noise_sigma = -1.0;
  try {
    RenderStereoPair(world, cam, Pose::Identity(), 0, bad);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synth.noise_sigma"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace stereovo
