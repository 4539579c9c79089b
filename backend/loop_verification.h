#pragma once

#include <array>
#include <cstdint>
#include <utility>
#include <vector>

#include "backend/loop_keyframes.h"
#include "backend/loop_options.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/util/enum_names.h"

namespace stereovo {

// Why a loop candidate was not accepted (kNone: it was).
enum class LoopRejection {
  kNone,
  kFewMatches,         // fewer descriptor matches than min_inliers
  kNoPose,             // P3P RANSAC found no pose
  kFewInliers,         // the refined pose has fewer than min_inliers inliers
  kLowInlierRatio,     // ... or fewer than min_inlier_ratio of the matches
  kOdometryDisagrees,  // the relative pose lies outside the drift bound of the odometry's
  kNoAgreement,        // verified, but no neighbouring pair agrees with it
};
constexpr std::array<EnumName<LoopRejection>, 7> EnumNames(LoopRejection) {
  return {{{LoopRejection::kNone, "accepted"},
           {LoopRejection::kFewMatches, "few_matches"},
           {LoopRejection::kNoPose, "no_pose"},
           {LoopRejection::kFewInliers, "few_inliers"},
           {LoopRejection::kLowInlierRatio, "low_inlier_ratio"},
           {LoopRejection::kOdometryDisagrees, "odometry_disagrees"},
           {LoopRejection::kNoAgreement, "no_agreement"}}};
}

struct LoopVerification {
  LoopRejection rejection = LoopRejection::kNone;
  Pose T_a_b = Pose::Identity();  // b's camera in a's camera frame, as the images say
  int matches = 0;
  int inliers = 0;
  double inlier_ratio = 0.0;
  // The refined pose's inliers: (a's feature, b's feature), indices into LoopKeyframe::features.
  std::vector<std::pair<int, int>> inlier_matches;
};

// Verifies that keyframe b sees a's place: b's features matched to a's stereo points by
// descriptor, P3P RANSAC (seeded: the same inputs give the same result), the robust pose
// refinement with b's stereo residual, then the inlier bounds and the agreement with the
// odometry's relative pose `odometry_T_a_b` over `path_m` of path (LoopOptions). A keypoint's
// pixel sigma is octave_scale^octave (the pyramid's scale factor).
LoopVerification VerifyLoop(const StereoCamera& camera, const LoopKeyframe& a,
                            const LoopKeyframe& b, const Pose& odometry_T_a_b, double path_m,
                            double octave_scale, const LoopOptions& options, uint64_t seed);

// Translation (m) and rotation (deg) between two poses.
struct PoseDifference {
  double meters = 0.0;
  double degrees = 0.0;
};
PoseDifference DifferenceOf(const Pose& x, const Pose& y);

}  // namespace stereovo
