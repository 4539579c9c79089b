#include "core/eval/trajectory_association.h"

#include <cstdint>
#include <limits>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

constexpr int64_t kMs = 1000000;  // nanoseconds

// (est, gt) index pairs of an association.
std::vector<std::pair<int, int>> Indices(const std::vector<AssociatedPair>& pairs) {
  std::vector<std::pair<int, int>> out;
  for (const AssociatedPair& p : pairs) out.emplace_back(p.est, p.gt);
  return out;
}

std::vector<int64_t> Regular(int count, int64_t start, int64_t step) {
  std::vector<int64_t> t;
  for (int i = 0; i < count; ++i) t.push_back(start + i * step);
  return t;
}

TEST(TimeAssociation, IdenticalTimesPairEveryPoseInOrder) {
  const std::vector<int64_t> t = Regular(20, 1403715273262142976, 50 * kMs);
  const std::vector<AssociatedPair> pairs = AssociateByTime(t, t, TimeAssociationOptions());
  ASSERT_EQ(pairs.size(), 20u);
  for (int i = 0; i < 20; ++i) {
    EXPECT_EQ(pairs[i].est, i);
    EXPECT_EQ(pairs[i].gt, i);
    EXPECT_EQ(pairs[i].diff_ns, 0);
  }
  EXPECT_EQ(MaxTimeDifferenceSeconds(pairs), 0.0);
}

TEST(TimeAssociation, JitterWithinToleranceKeepsTheNearest) {
  // Ground truth at 200 Hz, the camera at 20 Hz with up to 2 ms of jitter.
  const std::vector<int64_t> gt = Regular(400, 0, 5 * kMs);
  std::vector<int64_t> est = Regular(40, 0, 50 * kMs);
  for (size_t i = 0; i < est.size(); ++i) est[i] += (i % 2 ? 2 : -1) * kMs + 3;
  est[0] = 0;  // nothing before the first ground-truth time
  const std::vector<AssociatedPair> pairs = AssociateByTime(gt, est, TimeAssociationOptions());
  ASSERT_EQ(pairs.size(), est.size());
  for (size_t i = 0; i < est.size(); ++i) {
    EXPECT_EQ(pairs[i].est, static_cast<int>(i));
    EXPECT_EQ(pairs[i].gt, static_cast<int>(10 * i)) << i;  // 2 ms is nearer than the next 5 ms
  }
  EXPECT_NEAR(MaxTimeDifferenceSeconds(pairs), 0.002, 1e-8);
}

TEST(TimeAssociation, GapsInTheGroundTruthDropThosePoses) {
  std::vector<int64_t> gt;
  for (int64_t t : Regular(30, 0, 100 * kMs)) {
    if (t < 1000 * kMs || t >= 1500 * kMs) gt.push_back(t);  // 1.0-1.4 s missing
  }
  const std::vector<int64_t> est = Regular(30, 0, 100 * kMs);
  const std::vector<AssociatedPair> pairs = AssociateByTime(gt, est, TimeAssociationOptions());
  ASSERT_EQ(pairs.size(), 25u);
  for (const AssociatedPair& p : pairs) {
    EXPECT_FALSE(p.est >= 10 && p.est < 15) << p.est;
    EXPECT_EQ(est[p.est], gt[p.gt]);
  }
}

TEST(TimeAssociation, NothingWithinToleranceGivesNoPairs) {
  const std::vector<int64_t> gt = Regular(10, 0, 100 * kMs);
  const std::vector<int64_t> shifted = Regular(10, 50 * kMs, 100 * kMs);  // halfway between
  EXPECT_TRUE(AssociateByTime(gt, shifted, TimeAssociationOptions()).empty());
  const std::vector<int64_t> later = Regular(10, 3600000 * kMs, 100 * kMs);  // an hour later
  EXPECT_TRUE(AssociateByTime(gt, later, TimeAssociationOptions()).empty());
  EXPECT_TRUE(AssociateByTime({}, gt, TimeAssociationOptions()).empty());
  EXPECT_TRUE(AssociateByTime(gt, {}, TimeAssociationOptions()).empty());
  // The tolerance is inclusive, as in evo.
  TimeAssociationOptions o;
  o.max_diff_s = 0.05;
  EXPECT_EQ(AssociateByTime(gt, shifted, o).size(), 10u);
}

TEST(TimeAssociation, OneToOneClosestFirst) {
  // Two estimate poses near one ground-truth pose: the closer one takes it, the other the
  // next-nearest still in range, or nothing.
  const std::vector<int64_t> gt = {0, 100 * kMs};
  const std::vector<int64_t> est = {1 * kMs, 3 * kMs, 95 * kMs};
  TimeAssociationOptions o;
  EXPECT_EQ(Indices(AssociateByTime(gt, est, o)),
            (std::vector<std::pair<int, int>>{{0, 0}, {2, 1}}));
  o.max_diff_s = 0.1;
  EXPECT_EQ(Indices(AssociateByTime(gt, est, o)),
            (std::vector<std::pair<int, int>>{{0, 0}, {2, 1}}));
  const std::vector<int64_t> two = {1 * kMs, 3 * kMs};
  EXPECT_EQ(Indices(AssociateByTime(gt, two, o)),
            (std::vector<std::pair<int, int>>{{0, 0}, {1, 1}}));
}

TEST(TimeAssociation, OffsetIsAddedToTheEstimateTimes) {
  const std::vector<int64_t> gt = Regular(10, 0, 100 * kMs);
  const std::vector<int64_t> est = Regular(10, 450 * kMs, 100 * kMs);
  TimeAssociationOptions o;
  EXPECT_TRUE(AssociateByTime(gt, est, o).empty());  // 50 ms from every ground-truth time
  o.offset_s = -0.25;
  const std::vector<AssociatedPair> pairs = AssociateByTime(gt, est, o);
  ASSERT_EQ(pairs.size(), 8u);  // 0.2-0.9 s; the last two fall after the ground truth
  EXPECT_EQ(pairs.front().est, 0);
  EXPECT_EQ(pairs.front().gt, 2);
  EXPECT_EQ(pairs.front().diff_ns, 0);
  EXPECT_EQ(pairs.back().est, 7);
  EXPECT_EQ(pairs.back().gt, 9);
}

TEST(TimeAssociation, UnsortedInputGivesPairsInEstimateTimeOrder) {
  const std::vector<int64_t> gt = {300 * kMs, 0, 200 * kMs, 100 * kMs};
  const std::vector<int64_t> est = {200 * kMs, 0, 100 * kMs};
  EXPECT_EQ(Indices(AssociateByTime(gt, est, TimeAssociationOptions())),
            (std::vector<std::pair<int, int>>{{1, 1}, {2, 3}, {0, 2}}));
}

// The shared EuRoC ground truth (groundtruth_body.tum) writes seconds with 5 decimals, so its
// times are up to 5 us off the camera's nanosecond timestamps: well within the tolerance.
TEST(TimeAssociation, TumGroundTruthRoundedTo10usMatchesNanosecondTimes) {
  const std::vector<int64_t> cam = {1403715273262142976, 1403715273312143104, 1403715273362142976,
                                    1403715273412143104};
  // 1403715273.26214, .31214, .36214, .41214 as TUM text, then read exactly.
  const std::vector<int64_t> gt = {1403715273262140000, 1403715273312140000, 1403715273362140000,
                                   1403715273412140000};
  const std::vector<AssociatedPair> pairs = AssociateByTime(gt, cam, TimeAssociationOptions());
  ASSERT_EQ(pairs.size(), 4u);
  for (int i = 0; i < 4; ++i) EXPECT_EQ(pairs[i].gt, i);
  EXPECT_EQ(pairs[0].diff_ns, 2976);
  EXPECT_EQ(pairs[1].diff_ns, 3104);
  EXPECT_LT(MaxTimeDifferenceSeconds(pairs), 5e-6);
  // Even a tolerance of 10 us finds them: the comparison is exact, in integers.
  TimeAssociationOptions tight;
  tight.max_diff_s = 1e-5;
  EXPECT_EQ(AssociateByTime(gt, cam, tight).size(), 4u);
  tight.max_diff_s = 3e-6;
  EXPECT_EQ(AssociateByTime(gt, cam, tight).size(), 2u);  // the two 2.976 us apart
}

TEST(TimeAssociation, ValidateRejectsBadOptions) {
  TimeAssociationOptions o;
  EXPECT_NO_THROW(o.Validate());
  o.max_diff_s = -0.1;
  EXPECT_THROW(o.Validate(), InputError);
  o.max_diff_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(o.Validate(), InputError);
  o = TimeAssociationOptions();
  o.offset_s = std::numeric_limits<double>::infinity();
  EXPECT_THROW(o.Validate(), InputError);
  o.offset_s = 2e6;
  EXPECT_THROW(o.Validate(), InputError);
  EXPECT_THROW(AssociateByTime({INT64_MAX}, {0}, TimeAssociationOptions()), InputError);
}

}  // namespace
}  // namespace stereovo
