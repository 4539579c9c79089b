#pragma once

#include <cstdint>
#include <vector>

namespace stereovo {

// Pairing of estimated poses with ground-truth poses by timestamp, as evo's and the TUM
// benchmark's `associate` do: every pair of an estimate time (plus offset) and a ground-truth time
// at most max_diff_s apart is a candidate; candidates are taken closest first, each pose at most
// once (one-to-one, nearest). Times are integer nanoseconds, so that EuRoC's 19-digit
// timestamps are compared exactly.
struct TimeAssociationOptions {
  double max_diff_s = 0.01;  // evo's default --t_max_diff
  double offset_s = 0.0;     // added to the estimate's times

  // Throws InputError: max_diff_s not in [0, 1e6] or offset_s not within +-1e6 s.
  void Validate() const;
};

struct AssociatedPair {
  int est = 0;          // index into the estimate
  int gt = 0;           // index into the ground truth
  int64_t diff_ns = 0;  // est time + offset - gt time
};

// The pairs, ordered by the estimate's time (then index). Neither list needs to be sorted.
// Throws InputError for a time beyond +-9e9 s.
std::vector<AssociatedPair> AssociateByTime(const std::vector<int64_t>& gt_ns,
                                            const std::vector<int64_t>& est_ns,
                                            const TimeAssociationOptions& options);

// The largest |diff_ns| of the pairs, in seconds (0 for none).
double MaxTimeDifferenceSeconds(const std::vector<AssociatedPair>& pairs);

}  // namespace stereovo
