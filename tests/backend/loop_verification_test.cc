#include "backend/loop_verification.h"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "backend/loop_world.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

// Two views of the same street, b 4 m behind a and turned by 5 deg, 1.5 m to the side.
struct TwoViews {
  StereoCamera camera = test::TestCamera();
  test::LoopWorld world;
  Pose T_w_a = test::CameraAt(Eigen::Vector3d(0, 0, 0), 0.0);
  Pose T_w_b = test::CameraAt(Eigen::Vector3d(1.5, 0, -4.0), 5.0 * M_PI / 180.0);
  LoopKeyframe a, b;

  TwoViews() {
    std::mt19937 rng(5);
    test::AddPoints({-15, -3, 5}, {-6, 2, 60}, 700, &rng, &world);
    test::AddPoints({6, -3, 5}, {15, 2, 60}, 700, &rng, &world);
    a = test::ViewOf(world, camera, T_w_a, 10, 0.3, 1);
    b = test::ViewOf(world, camera, T_w_b, 900, 0.3, 2);
  }
  Pose TrueT_a_b() const { return T_w_a.inverse() * T_w_b; }
};

TEST(LoopVerification, TheSamePlaceIsVerifiedWithItsRelativePose) {
  const TwoViews v;
  ASSERT_GT(v.a.features.size(), 300u);
  ASSERT_GT(v.b.features.size(), 300u);
  // The odometry puts b 1 m and 1 deg off: within the drift bound of 500 m of path.
  Pose odometry = v.TrueT_a_b();
  odometry.translation().x() += 1.0;
  odometry.linear() = ExpSO3(Eigen::Vector3d(0, 1.0 * M_PI / 180.0, 0)) * odometry.linear();
  const LoopVerification r = VerifyLoop(v.camera, v.a, v.b, odometry, 500.0, 1.2, LoopOptions(), 7);
  EXPECT_EQ(r.rejection, LoopRejection::kNone) << ToName(r.rejection);
  EXPECT_GT(r.inliers, 250);
  EXPECT_GT(r.inlier_ratio, 0.9);
  const PoseDifference error = DifferenceOf(r.T_a_b, v.TrueT_a_b());
  EXPECT_LT(error.meters, 0.05);
  EXPECT_LT(error.degrees, 0.1);
  // The inliers, as feature pairs: each one the same world point (descriptors are unique).
  ASSERT_EQ(r.inlier_matches.size(), static_cast<size_t>(r.inliers));
  for (const auto& [ia, ib] : r.inlier_matches) {
    EXPECT_EQ(cv::norm(v.a.descriptors.row(ia), v.b.descriptors.row(ib), cv::NORM_HAMMING), 0.0);
  }
  // Seeded: the same result again.
  const LoopVerification again =
      VerifyLoop(v.camera, v.a, v.b, odometry, 500.0, 1.2, LoopOptions(), 7);
  EXPECT_TRUE(again.T_a_b.matrix() == r.T_a_b.matrix());
  EXPECT_EQ(again.inliers, r.inliers);
}

TEST(LoopVerification, ALookAlikeFarFromTheOdometryIsRejected) {
  // The images agree, but the odometry puts b 40 m from a: beyond the 8 m bound of 500 m.
  const TwoViews v;
  Pose odometry = v.TrueT_a_b();
  odometry.translation().z() += 40.0;
  const LoopVerification r = VerifyLoop(v.camera, v.a, v.b, odometry, 500.0, 1.2, LoopOptions(), 7);
  EXPECT_EQ(r.rejection, LoopRejection::kOdometryDisagrees) << ToName(r.rejection);
  // So is one turned beyond the rotation bound (2 deg + 0.5 deg per 100 m: 4.5 deg).
  Pose turned = v.TrueT_a_b();
  turned.linear() = ExpSO3(Eigen::Vector3d(0, 6.0 * M_PI / 180.0, 0)) * turned.linear();
  EXPECT_EQ(VerifyLoop(v.camera, v.a, v.b, turned, 500.0, 1.2, LoopOptions(), 7).rejection,
            LoopRejection::kOdometryDisagrees);
}

TEST(LoopVerification, SameDescriptorsWithoutTheSameGeometryAreRejected) {
  // b sees the same descriptors on points in other places (a repeated texture on other
  // structure): the matches exist, one rigid motion explains few of them.
  TwoViews v;
  std::mt19937 rng(9);
  std::vector<int> order(static_cast<size_t>(v.b.descriptors.rows));
  for (size_t i = 0; i < order.size(); ++i) order[i] = static_cast<int>(i);
  std::shuffle(order.begin(), order.end(), rng);
  cv::Mat shuffled;
  for (const int i : order) shuffled.push_back(v.b.descriptors.row(i));
  v.b.descriptors = shuffled;
  const LoopVerification r =
      VerifyLoop(v.camera, v.a, v.b, v.TrueT_a_b(), 500.0, 1.2, LoopOptions(), 7);
  EXPECT_NE(r.rejection, LoopRejection::kNone);
  EXPECT_LT(r.inliers, LoopOptions().min_inliers);
}

TEST(LoopVerification, DifferentPlacesHaveFewMatches) {
  TwoViews v;
  test::LoopWorld other;
  std::mt19937 rng(11);
  test::AddPoints({-15, -3, 5}, {15, 2, 60}, 1400, &rng, &other);
  const LoopKeyframe elsewhere = test::ViewOf(other, v.camera, v.T_w_b, 900, 0.3, 2);
  const LoopVerification r =
      VerifyLoop(v.camera, v.a, elsewhere, v.TrueT_a_b(), 500.0, 1.2, LoopOptions(), 7);
  EXPECT_EQ(r.rejection, LoopRejection::kFewMatches) << ToName(r.rejection);
}

}  // namespace
}  // namespace stereovo
