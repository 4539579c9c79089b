#include "apps/shard_plan.h"

#include <algorithm>
#include <numeric>
#include <stdexcept>

#include "core/util/error.h"

namespace stereovo {

namespace {
constexpr int kMaxShards = 10000;

// A positive decimal number of at most 5 digits, or -1.
int ShardNumber(const std::string& text) {
  if (text.empty() || text.size() > 5 ||
      text.find_first_not_of("0123456789") != std::string::npos) {
    return -1;
  }
  return std::stoi(text);
}
}  // namespace

ShardSpec ParseShardSpec(const std::string& text) {
  const size_t slash = text.find('/');
  const int k = slash == std::string::npos ? -1 : ShardNumber(text.substr(0, slash));
  const int n = slash == std::string::npos ? -1 : ShardNumber(text.substr(slash + 1));
  if (k < 1 || n < 1 || n > kMaxShards || k > n) {
    throw InputError("--shard: '" + text +
                     "' is not K/N with 1 <= K <= N <= " + std::to_string(kMaxShards));
  }
  return {k, n};
}

std::vector<std::vector<std::string>> PlanShards(const std::vector<std::string>& names,
                                                 const std::vector<size_t>& frame_counts,
                                                 int shard_count) {
  if (shard_count < 1 || names.size() != frame_counts.size()) {
    throw std::invalid_argument("PlanShards: needs one frame count per name and a shard");
  }
  std::vector<size_t> order(names.size());
  std::iota(order.begin(), order.end(), size_t{0});
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    if (frame_counts[a] != frame_counts[b]) return frame_counts[a] > frame_counts[b];
    return names[a] < names[b];
  });
  std::vector<size_t> load(shard_count, 0);
  std::vector<int> shard_of(names.size(), 0);
  for (const size_t i : order) {
    // min_element returns the first of equal minima: the lowest shard.
    const size_t s = std::min_element(load.begin(), load.end()) - load.begin();
    shard_of[i] = static_cast<int>(s);
    load[s] += frame_counts[i];
  }
  std::vector<std::vector<std::string>> shards(shard_count);
  for (size_t i = 0; i < names.size(); ++i) shards[shard_of[i]].push_back(names[i]);
  return shards;
}

}  // namespace stereovo
