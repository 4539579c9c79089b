// libFuzzer target for the pose file readers (ReadKittiPoses, ReadTrajectory: KITTI, TUM or the
// EuRoC ground-truth CSV).
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "fuzz_support.h"

namespace {

void CheckFinite(const std::vector<stereovo::Pose>& poses) {
  for (const stereovo::Pose& T : poses) {
    if (!T.matrix().allFinite()) __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = stereovo::fuzz::WriteInput("poses", ".txt", data, size);
  try {
    CheckFinite(stereovo::ReadKittiPoses(path));
  } catch (const stereovo::InputError&) {
  }
  try {
    const stereovo::Trajectory traj = stereovo::ReadTrajectory(path);
    CheckFinite(traj.poses);
    if (!traj.timestamps.empty() && traj.timestamps.size() != traj.poses.size()) __builtin_trap();
    if (!traj.timestamps_ns.empty() && traj.timestamps_ns.size() != traj.poses.size()) {
      __builtin_trap();
    }
  } catch (const stereovo::InputError&) {
  }
  return 0;
}
