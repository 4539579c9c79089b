#include "core/eval/trajectory_metrics.h"

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <Eigen/SVD>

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

// A wavy drive in the x-z plane with some height change, about 1 m a frame.
std::vector<Pose> Wavy(int frames) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    const double s = i;
    const double yaw = 0.6 * std::sin(s / 40.0);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
    poses.push_back(
        MakePose(R, Eigen::Vector3d(30.0 * std::sin(s / 60.0), 0.5 * std::sin(s / 25.0), s)));
  }
  return poses;
}

// Direct rigid alignment by SVD (Kabsch), written out in full: R, t minimizing
// sum |gt_i - (R est_i + t)|^2; returns the RMSE after alignment.
double KabschRmse(const std::vector<Pose>& gt, const std::vector<Pose>& est) {
  Eigen::Vector3d mean_gt = Eigen::Vector3d::Zero(), mean_est = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < gt.size(); ++i) {
    mean_gt += gt[i].translation();
    mean_est += est[i].translation();
  }
  mean_gt /= gt.size();
  mean_est /= est.size();
  Eigen::Matrix3d H = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < gt.size(); ++i) {
    H += (est[i].translation() - mean_est) * (gt[i].translation() - mean_gt).transpose();
  }
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(H, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixV() * svd.matrixU().transpose()).determinant() < 0 ? -1.0 : 1.0;
  const Eigen::Matrix3d R = svd.matrixV() * D * svd.matrixU().transpose();
  const Eigen::Vector3d t = mean_gt - R * mean_est;
  double sum = 0.0;
  for (size_t i = 0; i < gt.size(); ++i) {
    sum += (R * est[i].translation() + t - gt[i].translation()).squaredNorm();
  }
  return std::sqrt(sum / gt.size());
}

TEST(TrajectoryMetrics, IdenticalEstimateHasZeroErrors) {
  const std::vector<Pose> gt = Wavy(500);
  EvaluationOptions o;
  o.kitti.lengths_m = {50, 100, 200};
  const TrajectoryEvaluation ev = EvaluateTrajectory(gt, gt, o);
  EXPECT_EQ(ev.frames, 500);
  EXPECT_GT(ev.path_length_m, 499.0);
  EXPECT_GT(ev.kitti.segment_count(), 0);
  EXPECT_NEAR(ev.kitti.t_err, 0.0, 1e-12);
  EXPECT_EQ(ev.kitti.r_err, 0.0);
  EXPECT_NEAR(ev.ate.rmse_m, 0.0, 1e-9);
  EXPECT_NEAR(ev.ate.max_m, 0.0, 1e-9);
  EXPECT_EQ(ev.rpe.pairs, 499);
  EXPECT_NEAR(ev.rpe.trans_rmse_m, 0.0, 1e-12);
  EXPECT_NEAR(ev.rpe.rot_rmse_deg, 0.0, 1e-12);
  EXPECT_NEAR(ev.endpoint_error_m, 0.0, 1e-12);
  EXPECT_NEAR(ev.drift_pct, 0.0, 1e-12);
}

TEST(TrajectoryMetrics, RigidlyMovedEstimateAlignsToZero) {
  const std::vector<Pose> gt = Wavy(400);
  const Pose T = MakePose(ExpSO3(Eigen::Vector3d(0.3, -1.1, 0.4)), Eigen::Vector3d(5, -2, 30));
  std::vector<Pose> est;
  for (const Pose& G : gt) est.push_back(T * G);
  const AteResult ate = ComputeAte(gt, est);
  EXPECT_NEAR(ate.rmse_m, 0.0, 1e-9);
  EXPECT_TRUE(ate.T_gt_est.isApprox(T.inverse(), 1e-9));
  // Relative motions are unchanged by a change of world frame.
  EvaluationOptions o;
  o.kitti.lengths_m = {100};
  o.kitti.precision = KittiPrecision::kDouble;
  const TrajectoryEvaluation ev = EvaluateTrajectory(gt, est, o);
  EXPECT_NEAR(ev.kitti.t_err, 0.0, 1e-10);
  EXPECT_NEAR(ev.rpe.trans_rmse_m, 0.0, 1e-10);
  EXPECT_NEAR(ev.endpoint_error_m, 0.0, 1e-9);
}

TEST(TrajectoryMetrics, AteWithOffsetNoiseMatchesDirectSvd) {
  const std::vector<Pose> gt = Wavy(300);
  // Pure constant offset: absorbed by the alignment.
  std::vector<Pose> shifted = gt;
  for (Pose& T : shifted) T.translation() += Eigen::Vector3d(1, 2, 3);
  EXPECT_NEAR(ComputeAte(gt, shifted).rmse_m, 0.0, 1e-9);
  // Noise of known size (fixed seed): the aligned RMSE is what a direct SVD alignment gives and
  // no more than the unaligned RMS of the noise.
  std::mt19937 rng(7);
  std::normal_distribution<double> n(0.0, 0.25);
  std::vector<Pose> noisy = gt;
  double raw = 0.0;
  for (Pose& T : noisy) {
    const Eigen::Vector3d e(n(rng), n(rng), n(rng));
    T.translation() += e;
    raw += e.squaredNorm();
  }
  raw = std::sqrt(raw / noisy.size());
  const AteResult ate = ComputeAte(gt, noisy);
  EXPECT_NEAR(ate.rmse_m, KabschRmse(gt, noisy), 1e-10);
  EXPECT_LE(ate.rmse_m, raw + 1e-12);
  EXPECT_GT(ate.rmse_m, 0.9 * raw);  // 300 points barely reduce the noise
  EXPECT_GE(ate.max_m, ate.rmse_m);
  EXPECT_LE(ate.mean_m, ate.rmse_m + 1e-12);
}

TEST(TrajectoryMetrics, RpeEndpointAndDriftKnownAnswers) {
  std::vector<Pose> gt;
  for (int i = 0; i < 101; ++i) {
    gt.push_back(MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0, 0, i)));
  }
  std::vector<Pose> est = gt;
  for (Pose& T : est) T.translation() *= 1.01;
  EvaluationOptions o;
  o.kitti.lengths_m = {50};
  TrajectoryEvaluation ev = EvaluateTrajectory(gt, est, o);
  EXPECT_EQ(ev.rpe.pairs, 100);
  EXPECT_NEAR(ev.rpe.trans_rmse_m, 0.01, 1e-12);
  EXPECT_NEAR(ev.rpe.rot_rmse_deg, 0.0, 1e-12);
  EXPECT_NEAR(ev.path_length_m, 100.0, 1e-12);
  EXPECT_NEAR(ev.endpoint_error_m, 1.0, 1e-12);
  EXPECT_NEAR(ev.drift_pct, 1.0, 1e-12);

  // Endpoint error is measured in the first frame of each trajectory.
  est = gt;
  est.back().translation() += Eigen::Vector3d(3, 0, 4);
  const Pose world = MakePose(ExpSO3(Eigen::Vector3d(0, 0.7, 0)), Eigen::Vector3d(10, 0, -5));
  for (Pose& T : est) T = world * T;
  ev = EvaluateTrajectory(gt, est, o);
  EXPECT_NEAR(ev.endpoint_error_m, 5.0, 1e-9);
  EXPECT_NEAR(ev.drift_pct, 5.0, 1e-9);

  // A 1 degree yaw error on one step.
  est = gt;
  for (size_t i = 51; i < est.size(); ++i) {
    est[i] = est[50] *
             MakePose(ExpSO3(Eigen::Vector3d(0, M_PI / 180.0, 0)), Eigen::Vector3d::Zero()) *
             (gt[50].inverse() * gt[i]);
  }
  ev = EvaluateTrajectory(gt, est, o);
  EXPECT_NEAR(ev.rpe.rot_rmse_deg, std::sqrt(1.0 / 100.0), 1e-9);
}

TEST(TrajectoryMetrics, SingleFrameAndMismatch) {
  const std::vector<Pose> one{Pose::Identity()};
  const TrajectoryEvaluation ev = EvaluateTrajectory(one, one, EvaluationOptions());
  EXPECT_EQ(ev.frames, 1);
  EXPECT_EQ(ev.rpe.pairs, 0);
  EXPECT_EQ(ev.kitti.segment_count(), 0);
  EXPECT_TRUE(std::isnan(ev.drift_pct));
  EXPECT_THROW(EvaluateTrajectory(Wavy(10), Wavy(11), EvaluationOptions()), InputError);
  EXPECT_THROW(EvaluateTrajectory({}, {}, EvaluationOptions()), InputError);
}

TEST(TrajectoryMetrics, PoolsSegmentsOfSequences) {
  EvaluationOptions o;
  o.kitti.lengths_m = {50, 100};
  const std::vector<Pose> gt = Wavy(300);
  std::vector<Pose> est = gt;
  for (Pose& T : est) T.translation() *= 1.03;
  const TrajectoryEvaluation a = EvaluateTrajectory(gt, gt, o);
  const TrajectoryEvaluation b = EvaluateTrajectory(gt, est, o);
  const KittiMetricResult pooled = PoolKittiMetric({a, b}, o);
  EXPECT_EQ(pooled.segment_count(), a.kitti.segment_count() + b.kitti.segment_count());
  EXPECT_NEAR(pooled.t_err, 0.5 * (a.kitti.t_err + b.kitti.t_err), 1e-6);
}

TEST(TrajectoryAlignment, Sim3RecoversScaleAndSe3IsTheDefault) {
  const std::vector<Pose> gt = Wavy(120);
  // The estimate: half the size, in another world frame.
  const Pose world = MakePose(ExpSO3(Eigen::Vector3d(0.3, -1.0, 0.2)), Eigen::Vector3d(4, -2, 1));
  std::vector<Pose> est;
  for (const Pose& T : gt) {
    Pose half = T;
    half.translation() *= 0.5;
    est.push_back(world * half);
  }
  const AteResult sim3 = ComputeAte(gt, est, TrajectoryAlignment::kSim3);
  EXPECT_EQ(sim3.alignment, TrajectoryAlignment::kSim3);
  EXPECT_NEAR(sim3.scale, 2.0, 1e-9);
  EXPECT_LT(sim3.rmse_m, 1e-9);
  EXPECT_TRUE(sim3.T_gt_est.linear().isApprox(world.linear().transpose(), 1e-9));
  const AteResult se3 = ComputeAte(gt, est, TrajectoryAlignment::kSe3);
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_GT(se3.rmse_m, 1.0);
  // The default: the rigid alignment, bit for bit as before.
  const AteResult plain = ComputeAte(gt, est);
  EXPECT_EQ(plain.rmse_m, se3.rmse_m);
  EXPECT_EQ(plain.max_m, se3.max_m);
  EXPECT_EQ(plain.alignment, TrajectoryAlignment::kSe3);
  EvaluationOptions o;
  o.kitti.lengths_m = {20};
  EXPECT_EQ(EvaluateTrajectory(gt, est, o).ate.rmse_m, se3.rmse_m);
  o.alignment = TrajectoryAlignment::kSim3;
  const TrajectoryEvaluation ev = EvaluateTrajectory(gt, est, o);
  EXPECT_NEAR(ev.ate.scale, 2.0, 1e-9);
  // Only the ATE depends on the alignment.
  o.alignment = TrajectoryAlignment::kSe3;
  EXPECT_EQ(ev.rpe.trans_rmse_m, EvaluateTrajectory(gt, est, o).rpe.trans_rmse_m);
  EXPECT_EQ(ev.kitti.t_err, EvaluateTrajectory(gt, est, o).kitti.t_err);
}

TEST(TrajectoryAlignment, NoneComparesBothRelativeToTheirFirstPose) {
  const std::vector<Pose> gt = Wavy(80);
  const Pose world = MakePose(ExpSO3(Eigen::Vector3d(0.0, 0.7, 0.0)), Eigen::Vector3d(3, 0, 5));
  std::vector<Pose> est;
  for (const Pose& T : gt) est.push_back(world * T);
  // A rigid copy: nothing to see, with or without fitting.
  EXPECT_LT(ComputeAte(gt, est, TrajectoryAlignment::kNone).rmse_m, 1e-9);
  // An error at the start shows in full without fitting; Umeyama spreads it.
  est[0] = est[0] * MakePose(Eigen::Matrix3d::Identity(), Eigen::Vector3d(0.5, 0, 0));
  const AteResult none = ComputeAte(gt, est, TrajectoryAlignment::kNone);
  double sum_sq = 0.0;
  for (size_t i = 0; i < gt.size(); ++i) {
    const Eigen::Vector3d e =
        (est[0].inverse() * est[i]).translation() - (gt[0].inverse() * gt[i]).translation();
    sum_sq += e.squaredNorm();
  }
  EXPECT_NEAR(none.rmse_m, std::sqrt(sum_sq / gt.size()), 1e-9);
  EXPECT_EQ(none.scale, 1.0);
  EXPECT_GT(none.rmse_m, ComputeAte(gt, est, TrajectoryAlignment::kSe3).rmse_m);
  EXPECT_EQ(AllNames<TrajectoryAlignment>(), (std::vector<std::string>{"se3", "sim3", "none"}));
}

TEST(RelativePoseError, PairsByPathAndByTime) {
  // Poses 0.4 m apart: a pair every third pose (1.2 m >= 1 m), from pose 0.
  const std::vector<Pose> drive = test::StraightDrive(10, 0.4);
  EXPECT_EQ(RpePairsByPath(drive, 1.0), (PosePairs{{0, 3}, {3, 6}, {6, 9}}));
  EXPECT_TRUE(RpePairsByPath(drive, 10.0).empty());
  // 0.25 s apart with a gap: each pair ends at the first pose at least 1 s after its start.
  const std::vector<int64_t> ns = {0,          250000000,  500000000, 750000000,
                                   1000000000, 2500000000, 2750000000};
  EXPECT_EQ(RpePairsByTime(ns, 1.0), (PosePairs{{0, 4}, {4, 5}}));
  EXPECT_TRUE(RpePairsByTime({}, 1.0).empty());
}

TEST(RelativePoseError, OverOneMetreAndOneSecond) {
  const std::vector<Pose> gt = test::StraightDrive(31, 0.5);
  // Each step 10 % too long, and a yaw of 0.01 rad per step.
  std::vector<Pose> est{gt[0]};
  for (size_t i = 1; i < gt.size(); ++i) {
    est.push_back(est.back() *
                  MakePose(ExpSO3(Eigen::Vector3d(0, 0.01, 0)), Eigen::Vector3d(0, 0, 0.55)));
  }
  std::vector<int64_t> ns;
  for (int i = 0; i < 31; ++i) ns.push_back(int64_t{100000000} * i);  // 10 Hz
  EvaluationOptions o;
  o.kitti.lengths_m = {5};
  const TrajectoryEvaluation ev = EvaluateTrajectory(gt, est, ns, o);
  EXPECT_EQ(ev.rpe.pairs, 30);
  EXPECT_EQ(ev.rpe_1m.pairs, 15);  // every second pose
  EXPECT_EQ(ev.rpe_1s.pairs, 3);   // every tenth
  // Over two steps the estimate turns by 0.02 rad; over ten by 0.1 rad.
  EXPECT_NEAR(ev.rpe_1m.rot_rmse_deg, 0.02 * 180 / M_PI, 1e-9);
  EXPECT_NEAR(ev.rpe_1s.rot_rmse_deg, 0.1 * 180 / M_PI, 1e-9);
  // The per-pair errors against a direct computation.
  EXPECT_EQ(ComputeRpe(gt, est, RpePairsByPath(gt, 1.0)).trans_rmse_m, ev.rpe_1m.trans_rmse_m);
  const Pose e = (est[0].inverse() * est[10]).inverse() * (gt[0].inverse() * gt[10]);
  EXPECT_NEAR(ComputeRpe(gt, est, {{0, 10}}).trans_rmse_m, e.translation().norm(), 1e-12);
  EXPECT_GT(ev.rpe_1s.trans_rmse_m, 0.5);  // 10 % of 5 m, bent
  // The 1-frame RPE is unchanged by the new pairs, and the 1 s one needs times.
  EXPECT_EQ(ev.rpe.trans_rmse_m, ComputeRpe(gt, est).trans_rmse_m);
  const TrajectoryEvaluation untimed = EvaluateTrajectory(gt, est, o);
  EXPECT_EQ(untimed.rpe_1s.pairs, 0);
  EXPECT_TRUE(std::isnan(untimed.rpe_1s.trans_rmse_m));
  EXPECT_TRUE(std::isnan(untimed.rpe_1s.rot_rmse_deg));
  EXPECT_EQ(untimed.rpe_1m.trans_rmse_m, ev.rpe_1m.trans_rmse_m);
  EXPECT_EQ(untimed.ate.rmse_m, ev.ate.rmse_m);
  EXPECT_THROW(EvaluateTrajectory(gt, est, {0, 1}, o), InputError);
}

TEST(TrajectoryMetrics, Sequence00AteMatchesDirectSvd) {
  const std::string path = test::SharedDataDir() + "/kitti-gt/00.txt";
  STEREOVO_REQUIRE_SHARED_DATA(path);
  const std::vector<Pose> gt = ReadKittiPoses(path);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 0.02);
  std::vector<Pose> est{gt[0]};
  for (size_t i = 1; i < gt.size(); ++i) {
    Pose delta = gt[i - 1].inverse() * gt[i];
    delta.translation() = 0.995 * delta.translation() + Eigen::Vector3d(n(rng), n(rng), n(rng));
    est.push_back(est.back() * delta *
                  MakePose(ExpSO3(Eigen::Vector3d(0, 1e-5, 0)), Eigen::Vector3d::Zero()));
  }
  // Put the estimate in a different world frame: the alignment must undo it.
  const Pose world = MakePose(ExpSO3(Eigen::Vector3d(0.1, 2.0, -0.2)), Eigen::Vector3d(7, 1, 9));
  for (Pose& T : est) T = world * T;
  const TrajectoryEvaluation ev = EvaluateTrajectory(gt, est, EvaluationOptions());
  const double expected = KabschRmse(gt, est);
  EXPECT_GT(expected, 0.5);
  EXPECT_NEAR(ev.ate.rmse_m, expected, 1e-9 * expected);
  EXPECT_NEAR(ev.path_length_m, 3724.19, 0.01);
}

}  // namespace
}  // namespace stereovo
