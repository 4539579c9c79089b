#include "apps/shard_plan.h"

#include <algorithm>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"

namespace stereovo {
namespace {

using Shards = std::vector<std::vector<std::string>>;

TEST(ParseShardSpec, ReadsKOfN) {
  const ShardSpec a = ParseShardSpec("1/1");
  EXPECT_EQ(a.index, 1);
  EXPECT_EQ(a.count, 1);
  const ShardSpec b = ParseShardSpec("3/12");
  EXPECT_EQ(b.index, 3);
  EXPECT_EQ(b.count, 12);
  EXPECT_EQ(ParseShardSpec("010/10").index, 10);  // decimal, not octal
}

TEST(ParseShardSpec, RejectsAnythingElseNamingTheFlag) {
  for (const char* bad : {"0/2", "3/2", "1/0", "0/0", "abc", "", "1", "1/", "/2", "1/2/3", "-1/2",
                          "+1/2", " 1/2", "1/2 ", "1.0/2", "1/100000", "1e1/20"}) {
    try {
      ParseShardSpec(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("--shard: '" + std::string(bad) + "'", 0), 0u)
          << e.what();
    }
  }
}

TEST(PlanShards, LongestFirstToTheLeastLoadedShard) {
  // KITTI 00-10 frame counts.
  const std::vector<std::string> names = {"00", "01", "02", "03", "04", "05",
                                          "06", "07", "08", "09", "10"};
  const std::vector<size_t> frames = {4541, 1101, 4661, 801,  271, 2761,
                                      1101, 1101, 4071, 1591, 1201};
  // 02 4661 -> 1, 00 4541 -> 2, 08 4071 -> 3, 05 2761 -> 3 (6832), 09 1591 -> 2 (6132),
  // 10 1201 -> 1 (5862), 01 1101 -> 1 (6963), 06 1101 -> 2 (7233), 07 1101 -> 3 (7933),
  // 03 801 -> 1 (7764), 04 271 -> 2 (7504).
  EXPECT_EQ(PlanShards(names, frames, 3),
            (Shards{{"01", "02", "03", "10"}, {"00", "04", "06", "09"}, {"05", "07", "08"}}));
  // Every sequence in exactly one shard, for any count.
  for (int n = 1; n <= 13; ++n) {
    const Shards shards = PlanShards(names, frames, n);
    ASSERT_EQ(shards.size(), static_cast<size_t>(n));
    std::vector<std::string> all;
    for (const auto& s : shards) all.insert(all.end(), s.begin(), s.end());
    std::sort(all.begin(), all.end());
    EXPECT_EQ(all, names) << n;
  }
  EXPECT_EQ(PlanShards(names, frames, 1), Shards{names});
}

TEST(PlanShards, TiesByNameThenLowestShard) {
  // Equal lengths go by name: a, b, c fill shards 1, 2, 1 (shard 1 and 2 tie after a and b).
  EXPECT_EQ(PlanShards({"c", "b", "a"}, {10, 10, 10}, 2), (Shards{{"c", "a"}, {"b"}}));
  // The order inside a shard is the order given, not the order of assignment.
  EXPECT_EQ(PlanShards({"x", "y", "z"}, {1, 5, 3}, 2), (Shards{{"y"}, {"x", "z"}}));
}

TEST(PlanShards, MoreShardsThanSequencesLeavesShardsEmpty) {
  EXPECT_EQ(PlanShards({"06", "90", "91"}, {51, 40, 30}, 4), (Shards{{"06"}, {"90"}, {"91"}, {}}));
  EXPECT_EQ(PlanShards({"06", "90", "91"}, {51, 40, 30}, 2), (Shards{{"06"}, {"90", "91"}}));
  EXPECT_EQ(PlanShards({}, {}, 2), (Shards{{}, {}}));
}

}  // namespace
}  // namespace stereovo
