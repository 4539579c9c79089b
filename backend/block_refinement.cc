#include "backend/block_refinement.h"

#include <algorithm>
#include <unordered_map>

#include "core/util/free_memory.h"
#include "core/util/stage_timer.h"
#include "core/util/thread_attributes.h"

namespace stereovo {

struct BlockRefinement::Block {
  WindowProblem problem;  // solved in place
  int end = 0;
  bool last = false;
  Pose map_T_w_last = Pose::Identity();  // the map pose of keyframe end - 1 when built
  double build_s = 0.0;
  std::future<BatchRefineSummary> summary;
};

BlockRefinement::BlockRefinement(const BatchRefinerOptions& options, bool background,
                                 bool keep_archive)
    : refiner_(options),
      background_(background),
      keep_archive_(keep_archive),
      block_keyframes_(options.block_keyframes),
      overlap_(options.block_keyframes > 0 ? options.block_overlap : 0) {}

// A block still being solved is waited for (std::future's destructor): it only reads its own data.
BlockRefinement::~BlockRefinement() = default;

void BlockRefinement::Guide(std::vector<Pose> start_T_w_c, std::vector<LoopLandmark> shared) {
  guide_T_w_c_ = std::move(start_T_w_c);
  shared_ = std::move(shared);
}

Pose BlockRefinement::StartPose(int k, const Pose& map_T_w_c) const {
  if (k < static_cast<int>(refined_T_w_c_.size())) return refined_T_w_c_[static_cast<size_t>(k)];
  if (!guide_T_w_c_.empty()) return guide_T_w_c_.at(static_cast<size_t>(k));
  return correction_ * map_T_w_c;
}

void BlockRefinement::AddSharedLandmarks(int end, WindowProblem* problem) const {
  auto it = std::lower_bound(shared_.begin(), shared_.end(), finalized_,
                             [](const LoopLandmark& l, int k) { return l.keyframe_b < k; });
  if (it == shared_.end() || it->keyframe_b >= end) return;
  std::unordered_map<int, int> index = problem->KeyframeIndex();
  int id = -1;  // the map's landmark ids are >= 0
  for (; it != shared_.end() && it->keyframe_b < end; ++it) {
    auto a = index.find(it->keyframe_a);
    if (a == index.end()) {
      // Before the block (a < b): final.
      const Pose& final_T_w_a = refined_T_w_c_.at(static_cast<size_t>(it->keyframe_a));
      problem->keyframes.push_back({it->keyframe_a, final_T_w_a.inverse(), true});
      a = index.emplace(it->keyframe_a, static_cast<int>(problem->keyframes.size()) - 1).first;
    }
    const Pose T_w_a = problem->keyframes[static_cast<size_t>(a->second)].T_c_w.inverse();
    problem->landmarks.push_back({id, T_w_a * it->p_a, false});
    problem->observations.push_back(it->in_a);
    problem->observations.back().landmark_id = id;
    problem->observations.push_back(it->in_b);
    problem->observations.back().landmark_id = id;
    --id;
  }
}

void BlockRefinement::Advance(const StereoCamera& camera, WindowMap* map) {
  if (block_keyframes_ == 0) return;
  for (;;) {
    const int next_first = started_ ? started_->end - overlap_ : finalized_;
    if (map->num_archived_keyframes() < next_first + block_keyframes_) return;
    if (started_) LandBlock(map);  // its result is where the next block starts
    StartBlock(camera, finalized_ + block_keyframes_, false, *map);
    if (!background_) LandBlock(map);
  }
}

void BlockRefinement::Finish(const StereoCamera& camera, WindowMap* map) {
  if (started_) LandBlock(map);
  const int n = map->num_keyframes();
  if (n - finalized_ < 1) return;
  while (block_keyframes_ > 0 && n - finalized_ > block_keyframes_) {
    StartBlock(camera, finalized_ + block_keyframes_, false, *map);
    LandBlock(map);
  }
  StartBlock(camera, n, true, *map);
  LandBlock(map);
  for (int k = 0; k < n; ++k) map->SetKeyframePose(k, refined_T_w_c_[static_cast<size_t>(k)]);
  for (const int id : map->LandmarkIds()) {
    auto it = refined_points_.find(id);
    if (it != refined_points_.end()) map->SetLandmarkPoint(id, it->second);
  }
}

void BlockRefinement::StartBlock(const StereoCamera& camera, int end, bool last,
                                 const WindowMap& map) {
  Stopwatch watch;
  started_ = std::make_unique<Block>();
  started_->end = end;
  started_->last = last;
  started_->map_T_w_last = map.keyframe(end - 1).T_w_c;
  WindowProblem& problem = started_->problem;
  const int first = std::max(0, finalized_ - overlap_);
  const bool guided = !guide_T_w_c_.empty();
  // Guided: the overlap keyframes after the block, fixed at the guide's poses.
  const int stop = guided && !last ? std::min(map.num_keyframes(), end + overlap_) : end;
  problem = map.RefinementProblem(first, finalized_, stop);
  for (WindowKeyframe& kf : problem.keyframes) kf.fixed = kf.fixed || kf.id >= end;
  problem.disparity_offset = disparity_offset_;
  // Start values. A landmark moves with the newest keyframe observing it in the block: the
  // window solve placed it consistently with that keyframe's map pose.
  std::unordered_map<int, Pose> moved;  // keyframe id -> start pose * map pose^-1
  for (WindowKeyframe& kf : problem.keyframes) {
    const Pose map_T_w_c = kf.T_c_w.inverse();
    const Pose start = StartPose(kf.id, map_T_w_c);
    kf.T_c_w = start.inverse();
    moved.emplace(kf.id, start * map_T_w_c.inverse());
  }
  std::unordered_map<int, int> newest;  // landmark id -> newest observing keyframe
  for (const StereoObservation& o : problem.observations) {
    int& k = newest.emplace(o.landmark_id, o.keyframe_id).first->second;
    k = std::max(k, o.keyframe_id);
  }
  for (WindowLandmark& l : problem.landmarks) {
    auto it = refined_points_.find(l.id);
    l.p_w = it != refined_points_.end() ? it->second : moved.at(newest.at(l.id)) * l.p_w;
  }
  const size_t map_landmarks = problem.landmarks.size();
  if (guided) AddSharedLandmarks(end, &problem);
  stats_.shared_landmarks += static_cast<long long>(problem.landmarks.size() - map_landmarks);

  started_->build_s = watch.ElapsedMs() / 1000.0;
  const BatchRefiner& refiner = refiner_;
  WindowProblem* solved = &problem;
  if (background_) {
    started_->summary = std::async(std::launch::async, [&refiner, camera, solved] {
      NameCurrentThread("block-refine");
      LowerCurrentThreadPriority(10);  // after tracking and the window solves
      return refiner.Refine(camera, solved);
    });
  } else {
    std::promise<BatchRefineSummary> done;
    done.set_value(refiner.Refine(camera, solved));
    started_->summary = done.get_future();
  }
}

void BlockRefinement::LandBlock(WindowMap* map) {
  Stopwatch watch;
  std::unique_ptr<Block> block = std::move(started_);
  const BatchRefineSummary summary = block->summary.get();
  const WindowProblem& problem = block->problem;
  const int end = block->end;
  // Not usable: the problem is as it was, at the start values, which are then kept.
  refined_T_w_c_.resize(static_cast<size_t>(end));
  for (const WindowKeyframe& kf : problem.keyframes) {
    if (kf.id >= finalized_ && kf.id < end) {
      refined_T_w_c_[static_cast<size_t>(kf.id)] = kf.T_c_w.inverse();
    }
  }
  refined_points_.clear();
  for (const WindowLandmark& l : problem.landmarks) {
    if (l.id >= 0) refined_points_.emplace(l.id, l.p_w);  // not the shared ones (guided)
  }
  correction_ = refined_T_w_c_.back() * block->map_T_w_last.inverse();
  finalized_ = block->last ? end : end - overlap_;
  if (!keep_archive_) map->DropArchivedBefore(std::max(0, finalized_ - overlap_));

  ++stats_.blocks;
  stats_.failed_blocks += summary.usable ? 0 : 1;
  stats_.keyframes = finalized_;
  stats_.landmarks += static_cast<long long>(problem.landmarks.size());
  stats_.initial_cost += summary.initial_cost;
  stats_.final_cost += summary.final_cost;
  stats_.iterations += summary.iterations;
  stats_.unconverged_blocks += summary.usable && !summary.converged ? 1 : 0;
  // Building, solving (wherever it ran) and taking the result.
  stats_.seconds += block->build_s + summary.solve_time_s + watch.ElapsedMs() / 1000.0;
  block.reset();
  ReturnFreeMemory();
}

}  // namespace stereovo
