#include "core/eval/kitti_metric.h"

#include <algorithm>
#include <cmath>
#include <iostream>
#include <random>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

Pose MakePose(const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  Pose T = Pose::Identity();
  T.linear() = R;
  T.translation() = t;
  return T;
}

Eigen::Matrix3d Yaw(double angle) {  // about the camera's y axis (KITTI: y points down)
  return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitY()).toRotationMatrix();
}

// Straight drive along z, `step` metres a frame, identity rotations.
std::vector<Pose> Straight(int frames, double step) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    poses.push_back(MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, step * i)));
  }
  return poses;
}

// Drive on a circle of radius r, heading along the tangent, `step` metres of arc a frame.
std::vector<Pose> Circle(int frames, double step, double r) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    const double a = step * i / r;
    poses.push_back(
        MakePose(Yaw(a), Eigen::Vector3d(r * (1.0 - std::cos(a)), 0.0, r * std::sin(a))));
  }
  return poses;
}

std::vector<Pose> ScalePositions(std::vector<Pose> poses, double s) {
  for (Pose& T : poses) T.translation() *= s;
  return poses;
}

KittiMetricOptions DoubleOptions(std::vector<double> lengths) {
  KittiMetricOptions o;
  o.lengths_m = std::move(lengths);
  o.precision = KittiPrecision::kDouble;
  return o;
}

TEST(KittiMetric, DistancesAndLastFrame) {
  const std::vector<double> dist = TrajectoryDistances(Straight(5, 2.0));
  ASSERT_EQ(dist.size(), 5u);
  EXPECT_DOUBLE_EQ(dist[0], 0.0);
  EXPECT_DOUBLE_EQ(dist[4], 8.0);
  // Strictly greater: a segment of 4 m from frame 0 ends at frame 3 (6 m), not 2 (4 m).
  EXPECT_EQ(LastFrameFromSegmentLength(dist, 0, 4.0), 3);
  EXPECT_EQ(LastFrameFromSegmentLength(dist, 1, 3.9), 3);
  EXPECT_EQ(LastFrameFromSegmentLength(dist, 2, 4.0), -1);
}

TEST(KittiMetric, IdenticalEstimateHasZeroErrorInBothPrecisions) {
  const std::vector<Pose> gt = Circle(600, 1.3, 80.0);
  for (const KittiPrecision p : {KittiPrecision::kDevkitFloat, KittiPrecision::kDouble}) {
    KittiMetricOptions o;
    o.precision = p;
    const KittiMetricResult r = EvaluateKittiMetric(gt, gt, o);
    ASSERT_GT(r.segment_count(), 0);
    // acos of the trace (the devkit's formula) resolves angles of about 1e-8 rad in double; in
    // float the trace of a near-identity rounds to exactly 3.
    const double r_tol = p == KittiPrecision::kDouble ? 1e-9 : 0.0;
    for (const KittiSegmentError& e : r.segments) {
      EXPECT_NEAR(e.t_err, 0.0, 1e-12);
      EXPECT_NEAR(e.r_err, 0.0, r_tol);
    }
    EXPECT_NEAR(r.t_err, 0.0, 1e-12);
    EXPECT_NEAR(r.r_err, 0.0, r_tol);
  }
}

TEST(KittiMetric, OnePercentScaleOnStraightLineIsOnePercent) {
  const std::vector<Pose> gt = Straight(1000, 1.0);
  const std::vector<Pose> est = ScalePositions(gt, 1.01);
  // The devkit divides by the nominal length while a segment ends at the first frame strictly
  // beyond it: with lengths a hair below 100 m, 200 m, ... the segments cover the nominal length
  // (to 1e-10 m) and the error is exactly 1%.
  const KittiMetricResult exact =
      EvaluateKittiMetric(gt, est, DoubleOptions({100 - 1e-10, 200 - 1e-10, 400 - 1e-10}));
  ASSERT_GT(exact.segment_count(), 0);
  for (const KittiSegmentError& e : exact.segments) EXPECT_NEAR(e.t_err, 0.01, 1e-9);
  EXPECT_NEAR(exact.t_err, 0.01, 1e-9);
  EXPECT_NEAR(exact.t_err_pct(), 1.0, 1e-7);
  EXPECT_NEAR(exact.r_err, 0.0, 1e-15);

  // With whole lengths the segment overshoots by one 1 m frame: 1% of (len + 1) / len.
  const KittiMetricResult d = EvaluateKittiMetric(gt, est, DoubleOptions({100, 200, 400}));
  ASSERT_EQ(d.segment_count(), exact.segment_count());
  for (const KittiSegmentError& e : d.segments) {
    EXPECT_EQ(e.last_frame - e.first_frame, static_cast<int>(e.length_m) + 1);
    EXPECT_NEAR(e.t_err, 0.01 * (e.length_m + 1.0) / e.length_m, 1e-12);
  }
  // The devkit's float arithmetic agrees to float precision.
  KittiMetricOptions devkit;
  devkit.lengths_m = {100, 200, 400};
  const KittiMetricResult f = EvaluateKittiMetric(gt, est, devkit);
  ASSERT_EQ(f.segment_count(), d.segment_count());
  EXPECT_NEAR(f.t_err, d.t_err, 1e-8);
}

TEST(KittiMetric, ScaleErrorOnCurveFollowsChordLength) {
  const std::vector<Pose> gt = Circle(2000, 0.7, 120.0);
  const std::vector<Pose> est = ScalePositions(gt, 1.01);
  const KittiMetricOptions o = DoubleOptions({100, 200, 300, 400, 500, 600, 700, 800});
  const KittiMetricResult r = EvaluateKittiMetric(gt, est, o);
  ASSERT_GT(r.segment_count(), 0);
  double sum = 0.0;
  for (const KittiSegmentError& e : r.segments) {
    // Pure scaling with the same rotations: the error is 0.01 times the chord, not the arc.
    const double chord = (gt[e.last_frame].translation() - gt[e.first_frame].translation()).norm();
    EXPECT_NEAR(e.t_err, 0.01 * chord / e.length_m, 1e-12);
    EXPECT_LT(e.t_err, 0.01 * (e.length_m + 0.7) / e.length_m);
    EXPECT_NEAR(e.r_err, 0.0, 1e-9);  // acos resolution, see above
    sum += 0.01 * chord / e.length_m;
  }
  EXPECT_NEAR(r.t_err, sum / r.segment_count(), 1e-12);
}

TEST(KittiMetric, ConstantYawDriftGivesAnalyticRotationError) {
  // Dead reckoning with an extra yaw of k rad per metre: every relative motion is rotated by
  // k * (distance travelled), so the rotation error of a segment is k * (dist[last] -
  // dist[first]) and r_err = that / len.
  const double k = 2e-4;
  const double step = 0.8;
  const std::vector<Pose> gt = Straight(1500, step);
  std::vector<Pose> est{gt[0]};
  for (size_t i = 1; i < gt.size(); ++i) {
    const Pose delta = gt[i - 1].inverse() * gt[i];
    est.push_back(est.back() * MakePose(Yaw(k * step), Eigen::Vector3d::Zero()) * delta);
  }
  const KittiMetricResult r = EvaluateKittiMetric(gt, est, DoubleOptions({100, 200, 400, 800}));
  ASSERT_GT(r.segment_count(), 0);
  double sum = 0.0;
  for (const KittiSegmentError& e : r.segments) {
    const double travelled = step * (e.last_frame - e.first_frame);
    EXPECT_NEAR(e.r_err, k * travelled / e.length_m, 1e-12);
    sum += k * travelled / e.length_m;
  }
  EXPECT_NEAR(r.r_err, sum / r.segment_count(), 1e-12);
  // The devkit's float acos is coarse: here (angles of 0.02 to 0.16 rad) it reads about 0.1% low.
  KittiMetricOptions devkit;
  devkit.lengths_m = {100, 200, 400, 800};
  EXPECT_NEAR(EvaluateKittiMetric(gt, est, devkit).r_err, r.r_err, 3e-3 * r.r_err);
}

TEST(KittiMetric, PerLengthMeansAndPooling) {
  const std::vector<Pose> gt = Straight(400, 1.0);
  const KittiMetricOptions o = DoubleOptions({50, 100});
  const KittiMetricResult a = EvaluateKittiMetric(gt, ScalePositions(gt, 1.02), o);
  const std::vector<Pose> gt2 = Straight(200, 1.0);
  const KittiMetricResult b = EvaluateKittiMetric(gt2, ScalePositions(gt2, 0.95), o);
  ASSERT_EQ(a.per_length.size(), 2u);
  EXPECT_EQ(a.per_length[0].segments + a.per_length[1].segments, a.segment_count());
  EXPECT_NEAR(a.per_length[0].t_err, 0.02 * 51.0 / 50.0, 1e-12);
  const KittiMetricResult pooled = PoolKittiResults({a, b}, o);
  EXPECT_EQ(pooled.segment_count(), a.segment_count() + b.segment_count());
  // The leaderboard pools segments: a weighted mean, not the mean of the two means.
  const double expected = (a.t_err * a.segment_count() + b.t_err * b.segment_count()) /
                          (a.segment_count() + b.segment_count());
  EXPECT_NEAR(pooled.t_err, expected, 1e-12);
}

TEST(KittiMetric, TooShortForAnySegment) {
  const std::vector<Pose> gt = Straight(20, 1.0);
  const KittiMetricResult r = EvaluateKittiMetric(gt, gt, KittiMetricOptions());
  EXPECT_EQ(r.segment_count(), 0);
  EXPECT_TRUE(std::isnan(r.t_err));
  EXPECT_TRUE(std::isnan(r.r_err));
  ASSERT_EQ(r.per_length.size(), 8u);
  EXPECT_EQ(r.per_length[0].segments, 0);
}

TEST(KittiMetric, RejectsBadOptionsAndSizes) {
  KittiMetricOptions o;
  o.lengths_m = {};
  EXPECT_THROW(o.Validate(), InputError);
  o.lengths_m = {100, -5};
  EXPECT_THROW(o.Validate(), InputError);
  o.lengths_m = {100, 100};
  EXPECT_THROW(o.Validate(), InputError);
  o.lengths_m = {100};
  o.step_frames = 0;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(ComputeKittiSegmentErrors(Straight(5, 1), Straight(6, 1), KittiMetricOptions()),
               InputError);
}

// ---------------------------------------------------------------------------------------------
// A second, independent implementation of the devkit loop on plain 4x4 matrices, with the
// devkit's float types when `devkit_float` is set.
struct ReferenceResult {
  int segments = 0;
  double t_err = 0.0;
  double r_err = 0.0;
};

ReferenceResult ReferenceKitti(const std::vector<Eigen::Matrix4d>& gt,
                               const std::vector<Eigen::Matrix4d>& est,
                               const std::vector<double>& lengths, bool devkit_float) {
  std::vector<double> dist_d(gt.size(), 0.0);
  std::vector<float> dist_f(gt.size(), 0.0f);
  for (size_t i = 1; i < gt.size(); ++i) {
    const double dx = gt[i](0, 3) - gt[i - 1](0, 3);
    const double dy = gt[i](1, 3) - gt[i - 1](1, 3);
    const double dz = gt[i](2, 3) - gt[i - 1](2, 3);
    dist_d[i] = dist_d[i - 1] + std::sqrt(dx * dx + dy * dy + dz * dz);
    const float fx = static_cast<float>(dx), fy = static_cast<float>(dy),
                fz = static_cast<float>(dz);
    dist_f[i] = dist_f[i - 1] + std::sqrt(fx * fx + fy * fy + fz * fz);
  }
  ReferenceResult out;
  double t_sum = 0.0, r_sum = 0.0;
  for (size_t first = 0; first < gt.size(); first += 10) {
    for (const double len : lengths) {
      size_t last = first;
      if (devkit_float) {
        const float limit = dist_f[first] + static_cast<float>(len);
        while (last < gt.size() && !(dist_f[last] > limit)) ++last;
      } else {
        while (last < gt.size() && !(dist_d[last] > dist_d[first] + len)) ++last;
      }
      if (last == gt.size()) continue;
      const Eigen::Matrix4d dg = gt[first].inverse() * gt[last];
      const Eigen::Matrix4d de = est[first].inverse() * est[last];
      const Eigen::Matrix4d err = de.inverse() * dg;
      double angle, trans;
      if (devkit_float) {
        const float tr = static_cast<float>(err(0, 0)) + static_cast<float>(err(1, 1)) +
                         static_cast<float>(err(2, 2));
        const float c = static_cast<float>((tr - 1.0) / 2.0);
        angle = std::acos(std::clamp(c, -1.0f, 1.0f));
        const Eigen::Vector3f t = err.block<3, 1>(0, 3).cast<float>();
        trans = std::sqrt(t.x() * t.x() + t.y() * t.y() + t.z() * t.z());
        const float lf = static_cast<float>(len);
        t_sum += static_cast<float>(trans) / lf;
        r_sum += static_cast<float>(angle) / lf;
      } else {
        angle = std::acos(std::clamp((err.block<3, 3>(0, 0).trace() - 1.0) / 2.0, -1.0, 1.0));
        trans = err.block<3, 1>(0, 3).norm();
        t_sum += trans / len;
        r_sum += angle / len;
      }
      ++out.segments;
    }
  }
  out.t_err = t_sum / out.segments;
  out.r_err = r_sum / out.segments;
  return out;
}

TEST(KittiMetric, Sequence00PerturbedMatchesIndependentImplementation) {
  const std::string path = test::SharedDataDir() + "/kitti-gt/00.txt";
  STEREOVO_REQUIRE_SHARED_DATA(path);
  const std::vector<Pose> gt = ReadKittiPoses(path);
  ASSERT_EQ(gt.size(), 4541u);
  // Dead reckoning of the ground-truth motion with 0.7% too much translation, a yaw drift of
  // 3e-5 rad per metre and noise on every step (fixed seed).
  std::mt19937 rng(42);
  std::normal_distribution<double> noise_t(0.0, 0.01);
  std::normal_distribution<double> noise_r(0.0, 2e-4);
  std::vector<Pose> est{gt[0]};
  for (size_t i = 1; i < gt.size(); ++i) {
    Pose delta = gt[i - 1].inverse() * gt[i];
    const double step = delta.translation().norm();
    delta.translation() =
        delta.translation() * 1.007 + Eigen::Vector3d(noise_t(rng), noise_t(rng), noise_t(rng));
    const Eigen::Vector3d w(noise_r(rng), 3e-5 * step + noise_r(rng), noise_r(rng));
    est.push_back(est.back() * delta * MakePose(ExpSO3(w), Eigen::Vector3d::Zero()));
  }
  std::vector<Eigen::Matrix4d> gt_m, est_m;
  for (size_t i = 0; i < gt.size(); ++i) {
    gt_m.push_back(gt[i].matrix());
    est_m.push_back(est[i].matrix());
  }
  const std::vector<double> lengths = {100, 200, 300, 400, 500, 600, 700, 800};

  const ReferenceResult ref_d = ReferenceKitti(gt_m, est_m, lengths, false);
  const KittiMetricResult lib_d = EvaluateKittiMetric(gt, est, DoubleOptions(lengths));
  EXPECT_EQ(lib_d.segment_count(), ref_d.segments);
  EXPECT_NEAR(lib_d.t_err, ref_d.t_err, 1e-10 * ref_d.t_err);
  EXPECT_NEAR(lib_d.r_err, ref_d.r_err, 1e-8 * ref_d.r_err);

  const ReferenceResult ref_f = ReferenceKitti(gt_m, est_m, lengths, true);
  const KittiMetricResult lib_f = EvaluateKittiMetric(gt, est, KittiMetricOptions());
  EXPECT_EQ(lib_f.segment_count(), ref_f.segments);
  EXPECT_NEAR(lib_f.t_err, ref_f.t_err, 1e-5 * ref_f.t_err);  // 4 significant digits and better
  EXPECT_NEAR(lib_f.r_err, ref_f.r_err, 1e-5 * ref_f.r_err);
  EXPECT_GT(lib_f.t_err, 0.005);
  std::cout << "[ info ] seq 00 perturbed: t_err " << lib_f.t_err_pct() << " % (double "
            << lib_d.t_err_pct() << "), r_err " << lib_f.r_err_deg_per_100m()
            << " deg/100m (double " << lib_d.r_err_deg_per_100m() << "), " << lib_f.segment_count()
            << " segments\n";
}

}  // namespace
}  // namespace stereovo
