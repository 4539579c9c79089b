#pragma once

#include <future>
#include <map>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "backend/batch_refiner.h"
#include "backend/loop_landmarks.h"
#include "backend/window_map.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"

namespace stereovo {

// What the refinement did, for reports and progress lines.
struct BlockRefinementStats {
  int blocks = 0;
  int failed_blocks = 0;           // not usable: those keyframes keep their (corrected) poses
  int keyframes = 0;               // refined so far (final)
  long long landmarks = 0;         // summed over the blocks
  long long shared_landmarks = 0;  // guided: of them, loop landmarks (LoopLandmark)
  double initial_cost = 0.0;       // summed over the blocks
  double final_cost = 0.0;         // summed over the blocks
  int iterations = 0;              // Ceres iterations, summed over the blocks
  int unconverged_blocks = 0;      // the last solve stopped on its iteration limit
  double seconds = 0.0;
};

// The batch refinement of a run, block by block, so that its memory does not grow with the
// drive. Block b refines free keyframes [f, f + B) (B = block_keyframes) together with the O
// (block_overlap) keyframes before f, held fixed at their refined poses, which carry the
// landmarks and the gauge across the seam; its first B - O keyframes are then final and the last
// O start the next block from their refined poses. Keyframes after a block start from their
// window poses moved by the block's correction of its last keyframe, and so do the landmarks
// it did not refine. A block runs as soon as its keyframes have left the window (their
// observations are all archived then); the archive keeps only what a later block needs.
//
// The map's poses are not touched until Finish(): tracking sees the same map as without the
// refinement, and the result depends only on the map's content, so it is as deterministic as
// the run. With block_keyframes = 0 there is one block, over the whole run, at Finish().
//
// With `background`, a block is solved on a thread of its own (at a lower priority, named
// block-refine) while the run goes on; it lands when the next block is due or at Finish(). The
// next block is built only after it landed, so the result is the same as without.
//
// Guided (Guide()), for a second pass over a run whose keyframes a pose graph has placed: blocks
// start from the given poses, and each block also holds the block_overlap keyframes after it,
// fixed at them, so that a block is held towards the guide's placement at both of its ends
// (without, the blocks would return to the first pass's placement, and a loop's block would
// take up the misclosure the guide spread out). The observations still pull: where they and
// the guide disagree the result lies between them. Landmarks shared by two keyframes far
// apart (loops) join the block of the newer keyframe, with the older one fixed at its refined
// pose. A guided pass needs the whole archive: the first pass keeps it (`keep_archive`).
class BlockRefinement {
 public:
  // Validates. With `keep_archive`, nothing is dropped from the map's archive.
  BlockRefinement(const BatchRefinerOptions& options, bool background, bool keep_archive = false);
  ~BlockRefinement();

  // Refines every block whose keyframes have all left the window; drops from the map's archive
  // what no later block needs. Call after each new keyframe.
  void Advance(const StereoCamera& camera, WindowMap* map);
  // Refines the rest of the run and writes every keyframe's refined pose (and the window's
  // landmarks) into the map.
  void Finish(const StereoCamera& camera, WindowMap* map);

  const BlockRefinementStats& stats() const { return stats_; }
  // The disparity offset term of the blocks started from now on (window_problem.h).
  void SetDisparityOffset(const DisparityOffsetTerm& term) { disparity_offset_ = term; }
  // Guided refinement (above): start_T_w_c holds every keyframe's pose; `shared` is ordered by
  // keyframe_b. Call before the first block.
  void Guide(std::vector<Pose> start_T_w_c, std::vector<LoopLandmark> shared);

 private:
  struct Block;
  // Starts refining free keyframes [finalized_, end); `last`: all of them become final.
  void StartBlock(const StereoCamera& camera, int end, bool last, const WindowMap& map);
  // Waits for the started block and takes its result.
  void LandBlock(WindowMap* map);
  // Where keyframe k starts in a block (its pose in the map is `map_T_w_c`).
  Pose StartPose(int k, const Pose& map_T_w_c) const;
  // Adds the shared landmarks of the block's free keyframes [finalized_, end) (guided).
  void AddSharedLandmarks(int end, WindowProblem* problem) const;

  BatchRefiner refiner_;
  bool background_;
  bool keep_archive_;
  std::vector<Pose> guide_T_w_c_;     // guided: where each keyframe starts
  std::vector<LoopLandmark> shared_;  // guided: by keyframe_b
  std::unique_ptr<Block> started_;    // the block being solved, if any
  int block_keyframes_;
  int overlap_;
  int finalized_ = 0;                   // keyframes [0, finalized_) are final
  std::vector<Pose> refined_T_w_c_;     // keyframes [0, refined_T_w_c_.size()): final or carried
  Pose correction_ = Pose::Identity();  // refined * map pose of the last refined keyframe
  std::map<int, Eigen::Vector3d> refined_points_;  // the last block's landmarks
  BlockRefinementStats stats_;
  DisparityOffsetTerm disparity_offset_;
};

}  // namespace stereovo
