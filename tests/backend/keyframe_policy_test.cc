#include "backend/keyframe_policy.h"

#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

Pose At(double z) {
  Pose T = Pose::Identity();
  T.translation().z() = z;
  return T;
}

KeyframeOptions Options() {
  KeyframeOptions o;
  o.min_tracked_ratio = 0.5;
  o.min_tracked = 100;
  o.max_frames_between = 5;
  o.max_distance_m = 2.0;
  return o;
}

TEST(KeyframePolicy, NoKeyframeWhileTrackingHolds) {
  KeyframePolicy policy(Options());
  policy.NewReference(10);
  for (int frame = 11; frame < 15; ++frame) {
    EXPECT_FALSE(policy.NeedKeyframe(frame, At(0.1 * frame), 300, At(0.0))) << frame;
  }
}

TEST(KeyframePolicy, TooFewInliers) {
  KeyframePolicy policy(Options());
  policy.NewReference(0);
  EXPECT_TRUE(policy.NeedKeyframe(1, At(0.0), 99, At(0.0)));  // below the absolute floor
}

TEST(KeyframePolicy, RatioComparesWithTheFirstFrameTrackedAgainstTheReference) {
  KeyframePolicy policy(Options());
  policy.NewReference(0);
  EXPECT_FALSE(policy.NeedKeyframe(1, At(0.0), 400, At(0.0)));  // sets the count: 400
  EXPECT_FALSE(policy.NeedKeyframe(2, At(0.0), 200, At(0.0)));  // half of it: still enough
  EXPECT_TRUE(policy.NeedKeyframe(3, At(0.0), 199, At(0.0)));
  // A new reference starts a new count.
  policy.NewReference(3);
  EXPECT_FALSE(policy.NeedKeyframe(4, At(0.0), 300, At(0.0)));
  EXPECT_TRUE(policy.NeedKeyframe(5, At(0.0), 149, At(0.0)));
}

TEST(KeyframePolicy, FramesSinceTheReference) {
  KeyframePolicy policy(Options());
  policy.NewReference(20);
  EXPECT_FALSE(policy.NeedKeyframe(24, At(0.0), 300, At(0.0)));
  EXPECT_TRUE(policy.NeedKeyframe(25, At(0.0), 300, At(0.0)));
}

TEST(KeyframePolicy, DistanceFromTheReferenceWhereItIsNow) {
  KeyframePolicy policy(Options());
  policy.NewReference(0);
  EXPECT_FALSE(policy.NeedKeyframe(1, At(1.99), 300, At(0.0)));
  EXPECT_TRUE(policy.NeedKeyframe(2, At(2.0), 300, At(0.0)));
  // The reference moved (a window solve refined it): the distance is to its new pose.
  EXPECT_FALSE(policy.NeedKeyframe(3, At(2.5), 300, At(1.0)));
}

TEST(KeyframePolicy, EveryTrackedFrameWithMaxFramesBetweenOne) {
  KeyframeOptions o = Options();
  o.max_frames_between = 1;
  KeyframePolicy policy(o);
  policy.NewReference(7);
  EXPECT_TRUE(policy.NeedKeyframe(8, At(0.0), 1000, At(0.0)));
}

TEST(KeyframePolicy, EveryFrameWhileTheDisparityOffsetIsLarge) {
  KeyframeOptions o = Options();
  o.every_frame_above_offset_px = 0.3;
  KeyframePolicy policy(o);
  policy.NewReference(0);
  policy.SetDisparityOffset(-0.29);
  EXPECT_FALSE(policy.NeedKeyframe(1, At(0.0), 300, At(0.0)));
  policy.SetDisparityOffset(-0.31);
  EXPECT_TRUE(policy.NeedKeyframe(1, At(0.0), 300, At(0.0)));
  policy.SetDisparityOffset(0.31);
  EXPECT_TRUE(policy.NeedKeyframe(1, At(0.0), 300, At(0.0)));
  // 0: off.
  o.every_frame_above_offset_px = 0.0;
  KeyframePolicy off(o);
  off.NewReference(0);
  off.SetDisparityOffset(-1.3);
  EXPECT_FALSE(off.NeedKeyframe(1, At(0.0), 300, At(0.0)));
}

// The key each field is bound to is checked in odometry_config_test.cc.
TEST(KeyframeOptions, ValidateNamesTheOffsetField) {
  KeyframeOptions o;
  o.every_frame_above_offset_px = -0.1;
  try {
    o.Validate();
    FAIL() << "no error";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &o.every_frame_above_offset_px) << e.what();
  }
}

}  // namespace
}  // namespace stereovo
