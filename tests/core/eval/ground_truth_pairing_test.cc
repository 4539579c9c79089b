#include "core/eval/ground_truth_pairing.h"

#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

Pose At(double x, double yaw) {
  Pose p = Pose::Identity();
  p.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
  p.translation() = Eigen::Vector3d(x, 0.0, 0.5 * x);
  return p;
}

// `count` poses at 20 Hz from `start_ns`.
Trajectory Timed(int count, int64_t start_ns) {
  Trajectory t;
  for (int i = 0; i < count; ++i) {
    t.poses.push_back(At(0.1 * i, 0.01 * i));
    t.timestamps_ns.push_back(start_ns + i * 50000000LL);
    t.timestamps.push_back(static_cast<double>(t.timestamps_ns.back()) * 1e-9);
  }
  return t;
}

TEST(ReadGroundTruth, ReadsKittiTumAndEurocFolders) {
  test::TempDir dir;
  const Trajectory timed = Timed(5, 1403715273262142976LL);
  WriteKittiPoses(dir / "gt.txt", timed.poses);
  WriteTumTrajectory(dir / "gt.tum", timed);
  std::string file;
  const Trajectory kitti = ReadGroundTruth(dir / "gt.txt", &file);
  EXPECT_EQ(file, dir / "gt.txt");
  EXPECT_EQ(kitti.size(), 5u);
  EXPECT_FALSE(kitti.has_timestamps());
  const Trajectory tum = ReadGroundTruth(dir / "gt.tum", &file);
  EXPECT_TRUE(tum.has_timestamps());
  EXPECT_EQ(tum.timestamps_ns, timed.timestamps_ns);
  // A EuRoC sequence folder: its state_groundtruth_estimate0/data.csv is read.
  const std::string csv_dir = dir / "V1/mav0/state_groundtruth_estimate0";
  std::filesystem::create_directories(csv_dir);
  test::WriteTextFile(csv_dir + "/data.csv",
                      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                      "q_RS_y [], q_RS_z []\n"
                      "1403715273262142976,1,2,3,1,0,0,0\n"
                      "1403715273312142976,1.5,2,3,1,0,0,0\n");
  const Trajectory euroc = ReadGroundTruth(dir / "V1", &file);
  EXPECT_EQ(file, csv_dir + "/data.csv");
  ASSERT_EQ(euroc.size(), 2u);
  EXPECT_EQ(euroc.timestamps_ns[1], 1403715273312142976LL);
  EXPECT_THROW(ReadGroundTruth(dir / "missing.txt", &file), InputError);
}

TEST(PairByTime, PairsNearestTimesInTheEstimatesOrder) {
  const Trajectory gt = Timed(10, 1000000000LL);
  // The estimate starts 3 ground-truth poses later, 2 ms off, and runs past the ground truth.
  Trajectory est = Timed(10, 1000000000LL + 3 * 50000000LL + 2000000LL);
  const GroundTruthPairs pairs = PairByTime(gt, est, TimeAssociationOptions());
  ASSERT_EQ(pairs.size(), 7u);
  for (int k = 0; k < 7; ++k) {
    EXPECT_EQ(pairs.est[k], k);
    EXPECT_EQ(pairs.gt[k], k + 3);
  }
  EXPECT_NEAR(pairs.max_time_diff_s, 0.002, 1e-12);
  // Beyond --t-max-diff nothing pairs; that is for the caller to report.
  TimeAssociationOptions tight;
  tight.max_diff_s = 0.001;
  EXPECT_EQ(PairByTime(gt, est, tight).size(), 0u);
}

TEST(PairByIndex, PairsFromTheFirstGroundTruthPose) {
  const GroundTruthPairs pairs = PairByIndex(4, 3);
  EXPECT_EQ(pairs.gt, (std::vector<int>{4, 5, 6}));
  EXPECT_EQ(pairs.est, (std::vector<int>{0, 1, 2}));
  EXPECT_EQ(pairs.max_time_diff_s, 0.0);
  EXPECT_EQ(PairByIndex(0, 0).size(), 0u);
}

TEST(PairedPoses, TakesThePosesOfEachPair) {
  const Trajectory gt = Timed(8, 0);
  const Trajectory est = Timed(3, 0);
  std::vector<Pose> gt_poses;
  std::vector<Pose> est_poses;
  PairedPoses(gt, est, PairByIndex(5, 3), &gt_poses, &est_poses);
  ASSERT_EQ(gt_poses.size(), 3u);
  ASSERT_EQ(est_poses.size(), 3u);
  for (int k = 0; k < 3; ++k) {
    EXPECT_TRUE(gt_poses[k].isApprox(gt.poses[5 + k])) << k;
    EXPECT_TRUE(est_poses[k].isApprox(est.poses[k])) << k;
  }
  // A pair beyond either trajectory is a programming error, not a silent read.
  EXPECT_THROW(PairedPoses(gt, est, PairByIndex(6, 3), &gt_poses, &est_poses), std::out_of_range);
}

TEST(RelativeToFirst, MakesTheFirstPoseTheIdentity) {
  const std::vector<Pose> poses = {At(2.0, 0.3), At(3.0, 0.5), At(5.0, 0.2)};
  const std::vector<Pose> relative = RelativeToFirst(poses);
  ASSERT_EQ(relative.size(), 3u);
  EXPECT_TRUE(relative[0].isApprox(Pose::Identity(), 1e-12));
  for (size_t k = 1; k < poses.size(); ++k) {
    EXPECT_TRUE(relative[k].isApprox(poses[0].inverse() * poses[k], 1e-12)) << k;
  }
  EXPECT_TRUE(RelativeToFirst({}).empty());
}

}  // namespace
}  // namespace stereovo
