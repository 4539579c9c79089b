#include "apps/ground_truth_argument.h"

#include <cstdio>

#include "core/eval/ground_truth_pairing.h"
#include "core/util/error.h"

namespace stereovo {

RunGroundTruth ReadRunGroundTruth(const std::string& path, int first, int last) {
  RunGroundTruth gt;
  gt.path = path;
  gt.first_frame = first;
  std::string file;
  gt.trajectory = ReadGroundTruth(path, &file);
  if (gt.by_time()) return gt;
  const std::vector<Pose>& all = gt.trajectory.poses;
  if (static_cast<int>(all.size()) < last + 1) {
    throw InputError(path + ": has " + std::to_string(all.size()) + " poses, the run needs " +
                     std::to_string(last + 1));
  }
  WarnAboutGroundTruth(path, std::vector<Pose>(all.begin() + first, all.begin() + last + 1), first);
  return gt;
}

PairedRun PairRunWithGroundTruth(const RunGroundTruth& gt, const Trajectory& run) {
  GroundTruthPairs pairs;
  if (gt.by_time()) {
    pairs = PairByTime(gt.trajectory, run, TimeAssociationOptions{});
    if (pairs.size() < 2) {
      throw InputError("--gt " + gt.path + ": " + std::to_string(pairs.size()) + " of " +
                       std::to_string(run.size()) +
                       " frames are within 0.01 s of a ground-truth time; at least 2 are needed");
    }
  } else {
    pairs = PairByIndex(gt.first_frame, static_cast<int>(run.size()));
  }
  PairedRun paired;
  PairedPoses(gt.trajectory, run, pairs, &paired.gt, &paired.est);
  paired.gt = RelativeToFirst(paired.gt);
  paired.est = RelativeToFirst(paired.est);
  return paired;
}

std::vector<FrameRange> WarnAboutGroundTruth(const std::string& path, const std::vector<Pose>& gt,
                                             int first_frame) {
  std::vector<FrameRange> stretches = FindConstantRateStretches(gt);
  for (FrameRange& r : stretches) {
    r.first += first_frame;
    r.last += first_frame;
  }
  if (!stretches.empty()) {
    std::fprintf(stderr,
                 "warning: %s: %s: the rotation rate is constant to %.0e rad per frame, which "
                 "a car's is not (interpolated ground truth?); errors there measure the ground "
                 "truth as much as the estimate\n",
                 path.c_str(), FormatFrameRanges(stretches).c_str(),
                 GroundTruthCheckOptions().max_rate_change_rad);
  }
  return stretches;
}

}  // namespace stereovo
