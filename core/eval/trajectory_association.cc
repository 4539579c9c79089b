#include "core/eval/trajectory_association.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <numeric>
#include <string>

#include "core/util/error.h"

namespace stereovo {

namespace {

// Times beyond +-9e18 ns (285 years) are refused, so that a time plus the offset plus the
// tolerance (each at most 1e15 ns) cannot overflow int64_t.
constexpr int64_t kMaxAbsTimeNs = 9000000000000000000;

void CheckRange(const std::vector<int64_t>& times_ns, const char* what) {
  for (const int64_t t : times_ns) {
    if (t > kMaxAbsTimeNs || t < -kMaxAbsTimeNs) {
      throw InputError(std::string(what) + " time " + std::to_string(t) +
                       " ns is out of range for association (beyond 9e9 s)");
    }
  }
}

}  // namespace

void TimeAssociationOptions::Validate() const {
  if (!(max_diff_s >= 0.0 && max_diff_s <= 1e6)) {
    throw InputError("--t-max-diff must be in [0, 1e6] seconds, got " + std::to_string(max_diff_s));
  }
  if (!(std::fabs(offset_s) <= 1e6)) {
    throw InputError("--t-offset must be a finite number of seconds within +-1e6, got " +
                     std::to_string(offset_s));
  }
}

std::vector<AssociatedPair> AssociateByTime(const std::vector<int64_t>& gt_ns,
                                            const std::vector<int64_t>& est_ns,
                                            const TimeAssociationOptions& options) {
  options.Validate();
  CheckRange(gt_ns, "ground-truth");
  CheckRange(est_ns, "estimate");
  const int64_t max_diff = std::llround(options.max_diff_s * 1e9);
  const int64_t offset = std::llround(options.offset_s * 1e9);
  // Ground-truth indices in time order, to find each estimate time's candidates by bisection.
  std::vector<int> gt_order(gt_ns.size());
  std::iota(gt_order.begin(), gt_order.end(), 0);
  std::stable_sort(gt_order.begin(), gt_order.end(),
                   [&](int a, int b) { return gt_ns[a] < gt_ns[b]; });
  std::vector<int64_t> gt_sorted(gt_ns.size());
  for (size_t k = 0; k < gt_order.size(); ++k) gt_sorted[k] = gt_ns[gt_order[k]];

  std::vector<AssociatedPair> candidates;
  for (size_t i = 0; i < est_ns.size(); ++i) {
    const int64_t t = est_ns[i] + offset;
    auto it = std::lower_bound(gt_sorted.begin(), gt_sorted.end(), t - max_diff);
    for (; it != gt_sorted.end() && *it <= t + max_diff; ++it) {
      const int g = gt_order[it - gt_sorted.begin()];
      candidates.push_back({static_cast<int>(i), g, t - gt_ns[g]});
    }
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const AssociatedPair& a, const AssociatedPair& b) {
              const int64_t da = std::llabs(a.diff_ns);
              const int64_t db = std::llabs(b.diff_ns);
              if (da != db) return da < db;
              if (a.est != b.est) return a.est < b.est;
              return a.gt < b.gt;
            });
  std::vector<bool> est_used(est_ns.size(), false);
  std::vector<bool> gt_used(gt_ns.size(), false);
  std::vector<AssociatedPair> pairs;
  for (const AssociatedPair& c : candidates) {
    if (est_used[c.est] || gt_used[c.gt]) continue;
    est_used[c.est] = true;
    gt_used[c.gt] = true;
    pairs.push_back(c);
  }
  std::sort(pairs.begin(), pairs.end(), [&](const AssociatedPair& a, const AssociatedPair& b) {
    if (est_ns[a.est] != est_ns[b.est]) return est_ns[a.est] < est_ns[b.est];
    return a.est < b.est;
  });
  return pairs;
}

double MaxTimeDifferenceSeconds(const std::vector<AssociatedPair>& pairs) {
  int64_t max_abs = 0;
  for (const AssociatedPair& p : pairs) max_abs = std::max<int64_t>(max_abs, std::llabs(p.diff_ns));
  return static_cast<double>(max_abs) * 1e-9;
}

}  // namespace stereovo
