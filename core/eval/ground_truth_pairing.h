#pragma once

#include <string>
#include <vector>

#include "core/eval/trajectory_association.h"
#include "core/io/trajectory_io.h"

namespace stereovo {

// The ground truth that `stereovo eval --gt`, `run --gt` and `compare --gt` take, and the pairing
// of an estimate's poses with it: by frame index (KITTI pose files, no times) or by time (TUM,
// EuRoC, KITTI raw OXTS).

// Reads a ground truth: a KITTI raw drive's oxts/ folder (or the drive holding it) becomes poses
// of the rectified camera 00 with the packets' times (ReadKittiOxtsGroundTruth); anything else
// is a pose file (KITTI, TUM, EuRoC data.csv) or a EuRoC sequence folder, whose data.csv is read
// (ResolveGroundTruthPath). `*file` gets the path read. Throws InputError.
Trajectory ReadGroundTruth(const std::string& path, std::string* file);

// Pair k is ground-truth pose gt[k] with estimate pose est[k].
struct GroundTruthPairs {
  std::vector<int> gt;
  std::vector<int> est;
  double max_time_diff_s = 0.0;  // paired by time: the largest |time difference| of a pair
  size_t size() const { return est.size(); }
};

// By time (AssociateByTime over both trajectories' times, which both must have), in the
// estimate's time order. Any number of pairs, none included: callers word the error.
GroundTruthPairs PairByTime(const Trajectory& gt, const Trajectory& est,
                            const TimeAssociationOptions& options);

// Ground-truth pose gt_first + k with estimate pose k, for k in [0, count).
GroundTruthPairs PairByIndex(int gt_first, int count);

// The poses of the pairs, in pair order: (*gt_poses)[k] and (*est_poses)[k] of pair k.
void PairedPoses(const Trajectory& gt, const Trajectory& est, const GroundTruthPairs& pairs,
                 std::vector<Pose>* gt_poses, std::vector<Pose>* est_poses);

// The poses re-expressed relative to the first (T_0^-1 T_k), which becomes the identity.
std::vector<Pose> RelativeToFirst(const std::vector<Pose>& poses);

}  // namespace stereovo
