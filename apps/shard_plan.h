#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace stereovo {

// Shard K of N of a benchmark (`stereovo benchmark --shard K/N`), 1 <= index <= count.
struct ShardSpec {
  int index = 1;
  int count = 1;
};

// Parses "K/N" (decimal digits, 1 <= K <= N <= 10000). Throws InputError naming --shard.
ShardSpec ParseShardSpec(const std::string& text);

// Splits `names` (distinct sequence names, frame_counts[i] the frames of names[i]) into
// `shard_count` parts of about equal frame totals, the same on every machine: the sequences,
// longest first (equal lengths by name), go one by one to the shard with the fewest frames so
// far (equal totals: the lowest shard). Returns the names of each shard in the order of `names`;
// a shard may be empty when there are fewer sequences than shards.
std::vector<std::vector<std::string>> PlanShards(const std::vector<std::string>& names,
                                                 const std::vector<size_t>& frame_counts,
                                                 int shard_count);

}  // namespace stereovo
