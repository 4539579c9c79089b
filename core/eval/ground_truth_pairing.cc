#include "core/eval/ground_truth_pairing.h"

#include "core/io/euroc_ground_truth.h"
#include "core/io/kitti_oxts.h"

namespace stereovo {

Trajectory ReadGroundTruth(const std::string& path, std::string* file) {
  if (IsKittiOxtsFolder(path)) {
    *file = path;
    return ReadKittiOxtsGroundTruth(path);
  }
  *file = ResolveGroundTruthPath(path);
  return ReadTrajectory(*file);
}

GroundTruthPairs PairByTime(const Trajectory& gt, const Trajectory& est,
                            const TimeAssociationOptions& options) {
  const std::vector<AssociatedPair> associated =
      AssociateByTime(TimestampsInNs(gt), TimestampsInNs(est), options);
  GroundTruthPairs pairs;
  for (const AssociatedPair& p : associated) {
    pairs.gt.push_back(p.gt);
    pairs.est.push_back(p.est);
  }
  pairs.max_time_diff_s = MaxTimeDifferenceSeconds(associated);
  return pairs;
}

GroundTruthPairs PairByIndex(int gt_first, int count) {
  GroundTruthPairs pairs;
  for (int k = 0; k < count; ++k) {
    pairs.gt.push_back(gt_first + k);
    pairs.est.push_back(k);
  }
  return pairs;
}

void PairedPoses(const Trajectory& gt, const Trajectory& est, const GroundTruthPairs& pairs,
                 std::vector<Pose>* gt_poses, std::vector<Pose>* est_poses) {
  gt_poses->clear();
  est_poses->clear();
  for (size_t k = 0; k < pairs.size(); ++k) {
    gt_poses->push_back(gt.poses.at(static_cast<size_t>(pairs.gt[k])));
    est_poses->push_back(est.poses.at(static_cast<size_t>(pairs.est[k])));
  }
}

std::vector<Pose> RelativeToFirst(const std::vector<Pose>& poses) {
  if (poses.empty()) return {};
  const Pose inv0 = poses.front().inverse();
  std::vector<Pose> relative;
  relative.reserve(poses.size());
  for (const Pose& p : poses) relative.push_back(inv0 * p);
  return relative;
}

}  // namespace stereovo
