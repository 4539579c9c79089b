#include "backend/block_refinement.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

#include <gtest/gtest.h>

#include "core/geometry/se3.h"
#include "core/util/error.h"
#include "support/synthetic_scene.h"

namespace stereovo {
namespace {

// A drive through a field of points, fed to a WindowMap keyframe by keyframe as the odometry
// does (slide, add, refine what left the window): noisy stereo features, tracks by the true
// point, and keyframe poses that drift from the truth (the map's landmarks inherit the drift).
struct Drive {
  StereoCamera camera = test::TestCamera();
  std::vector<Pose> truth;  // T_w_c per keyframe
  std::vector<Pose> start;  // the drifted T_w_c the map is given
  std::vector<Eigen::Vector3d> points;
};

Drive MakeDrive(int keyframes) {
  Drive d;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> x(-15.0, 15.0), y(-3.0, 2.0),
      z(-5.0, 1.2 * keyframes + 60.0);
  for (int i = 0; i < 25 * keyframes; ++i) d.points.emplace_back(x(rng), y(rng), z(rng));
  std::normal_distribution<double> n(0.0, 1.0);
  Pose drift = Pose::Identity();
  for (int k = 0; k < keyframes; ++k) {
    Pose T = Pose::Identity();
    T.linear() = ExpSO3(Eigen::Vector3d(0.0, 0.3 * std::sin(0.1 * k), 0.0));
    T.translation() = Eigen::Vector3d(2.0 * std::sin(0.05 * k), 0.0, 1.2 * k);
    d.truth.push_back(T);
    if (k > 0) {  // per keyframe: about 1 % of the step and 0.05 deg
      Pose step = Pose::Identity();
      step.linear() = ExpSO3(test::Draw3(&n, &rng) * 0.05 * M_PI / 180.0);
      step.translation() = test::Draw3(&n, &rng) * 0.012;
      drift = drift * step;
    }
    d.start.push_back(drift * T);
  }
  return d;
}

struct Result {
  std::vector<Pose> T_w_c;
  size_t max_archived = 0;  // observations held by the archive, at most
  BlockRefinementStats stats;
};

// Feeds the drive to `map` keyframe by keyframe, refining as the odometry does (without
// Finish()).
void Feed(const Drive& d, BlockRefinement* refinement, WindowMap* map, Result* result) {
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::map<int, int> landmark_of;  // true point -> landmark id
  int next_id = 0;
  for (size_t k = 0; k < d.truth.size(); ++k) {
    StereoFeatures f;
    std::vector<WindowMap::Track> tracks;
    const Pose T_c_w = d.truth[k].inverse();
    for (size_t j = 0; j < d.points.size(); ++j) {
      const Eigen::Vector3d p = T_c_w * d.points[j];
      if (p.z() < 3.0 || p.z() > 40.0) continue;
      Eigen::Vector3d uvu = d.camera.ProjectStereo(p);
      if (!d.camera.InImage(uvu.x(), uvu.y(), 5.0) || uvu.z() < 0.0) continue;
      for (int i = 0; i < 3; ++i) uvu[i] += noise(rng);
      const int index = static_cast<int>(f.size());
      f.left.keypoints.emplace_back(static_cast<float>(uvu.x()), static_cast<float>(uvu.y()), 7.0f);
      f.u_right.push_back(static_cast<float>(uvu.z()));
      f.points.push_back(d.camera.Triangulate(uvu.x(), uvu.y(), uvu.x() - uvu.z()));
      f.trusted.push_back(true);
      auto it = landmark_of.find(static_cast<int>(j));
      if (it != landmark_of.end()) {
        tracks.emplace_back(it->second, index);
      } else {
        landmark_of[static_cast<int>(j)] = next_id++;  // the id AddKeyframe gives it
      }
    }
    f.left.descriptors = cv::Mat::zeros(static_cast<int>(f.size()), 32, CV_8U);
    map->SlideWindow();
    map->AddKeyframe(d.start[k], false, f, tracks);
    refinement->Advance(d.camera, map);
    result->max_archived = std::max(result->max_archived, map->archive().num_observations());
  }
}

Result Replay(const Drive& d, const BatchRefinerOptions& options, bool background = false) {
  WindowOptions window;
  window.size = 5;
  WindowMap map(window, true, [](int) { return 1.0; });
  BlockRefinement refinement(options, background);
  Result result;
  Feed(d, &refinement, &map, &result);
  refinement.Finish(d.camera, &map);
  for (int k = 0; k < map.num_keyframes(); ++k) result.T_w_c.push_back(map.keyframe(k).T_w_c);
  result.stats = refinement.stats();
  return result;
}

double MeanPositionError(const std::vector<Pose>& estimate, const std::vector<Pose>& truth) {
  double sum = 0.0;
  for (size_t k = 0; k < truth.size(); ++k) {
    sum += (estimate[k].translation() - truth[k].translation()).norm();
  }
  return sum / static_cast<double>(truth.size());
}

// The drive refined twice, as the odometry does with loops: the first pass keeps the archive,
// the second starts from the map as the first found it, guided by `guide` and `shared`.
Result ReplayGuided(const Drive& d, const BatchRefinerOptions& options,
                    const std::vector<Pose>& guide, const std::vector<LoopLandmark>& shared) {
  WindowOptions window;
  window.size = 5;
  WindowMap map(window, true, [](int) { return 1.0; });
  BlockRefinement first(options, false, /*keep_archive=*/true);
  Result result;
  Feed(d, &first, &map, &result);
  const WindowMap::Geometry before = map.SaveGeometry();
  first.Finish(d.camera, &map);
  map.RestoreGeometry(before);
  BlockRefinement second(options, false);
  second.Guide(guide, shared);
  second.Finish(d.camera, &map);
  for (int k = 0; k < map.num_keyframes(); ++k) result.T_w_c.push_back(map.keyframe(k).T_w_c);
  result.stats = second.stats();
  return result;
}

// The true points that keyframes a and b both see, as loop landmarks with noisy measurements.
std::vector<LoopLandmark> SharedLandmarks(const Drive& d, int a, int b, std::mt19937* rng) {
  std::normal_distribution<double> noise(0.0, 0.4);
  auto measure = [&](int k, const Eigen::Vector3d& p_w, Eigen::Vector3d* uvu) {
    const Eigen::Vector3d p = d.truth[static_cast<size_t>(k)].inverse() * p_w;
    if (p.z() < 3.0 || p.z() > 40.0) return false;
    *uvu = d.camera.ProjectStereo(p);
    if (!d.camera.InImage(uvu->x(), uvu->y(), 5.0) || uvu->z() < 0.0) return false;
    for (int i = 0; i < 3; ++i) (*uvu)[i] += noise(*rng);
    return true;
  };
  std::vector<LoopLandmark> shared;
  for (const Eigen::Vector3d& p_w : d.points) {
    LoopLandmark l;
    if (!measure(a, p_w, &l.in_a.uvu) || !measure(b, p_w, &l.in_b.uvu)) continue;
    l.keyframe_a = l.in_a.keyframe_id = a;
    l.keyframe_b = l.in_b.keyframe_id = b;
    l.p_a = d.camera.Triangulate(l.in_a.uvu.x(), l.in_a.uvu.y(), l.in_a.uvu.x() - l.in_a.uvu.z());
    shared.push_back(l);
  }
  return shared;
}

// A pose graph's output in miniature: the truth, with a stretch bent sideways by a ramp the
// observations do not support (a loop's correction spread over it) and the rest after it moved
// rigidly. Unguided, the blocks return to the observations' placement (the truth, up to 0.22 m
// from the guide); guided, each block holds the guide's placement where it ends (its next
// overlap keyframes are fixed there), so the result stays nearer the guide, and where guide and
// observations agree it is as good as the first pass.
TEST(BlockRefinement, AGuidedPassKeepsTowardsTheGuidesPlacement) {
  const Drive drive = MakeDrive(36);
  std::vector<Pose> guide = drive.truth;
  for (size_t k = 18; k < guide.size(); ++k) {
    guide[k].translation().x() += 0.02 * static_cast<double>(std::min<size_t>(k, 28) - 17);
  }
  BatchRefinerOptions blocks;
  blocks.block_keyframes = 8;
  blocks.block_overlap = 2;
  const Result first = Replay(drive, blocks);
  const Result r = ReplayGuided(drive, blocks, guide, {});
  EXPECT_EQ(r.stats.blocks, 6);
  EXPECT_EQ(r.stats.failed_blocks, 0);
  EXPECT_EQ(r.stats.shared_landmarks, 0);
  EXPECT_TRUE(r.T_w_c[0].isApprox(guide[0], 0.0));  // the gauge stays
  double guided_to_guide = 0.0, first_to_guide = 0.0, worst_before_bend = 0.0;
  for (size_t k = 0; k < guide.size(); ++k) {
    const double d = (r.T_w_c[k].translation() - guide[k].translation()).norm();
    if (k < 16) worst_before_bend = std::max(worst_before_bend, d);
    if (k < 18) continue;
    guided_to_guide += d;
    first_to_guide += (first.T_w_c[k].translation() - guide[k].translation()).norm();
  }
  std::printf(
      "mean distance to the guide after the bend: guided %.3f m, unguided %.3f m; worst before "
      "it %.4f m\n",
      guided_to_guide / 18.0, first_to_guide / 18.0, worst_before_bend);
  EXPECT_LT(guided_to_guide, 0.8 * first_to_guide);
  EXPECT_LT(worst_before_bend, 0.01);
  // Deterministic, bit for bit.
  const Result again = ReplayGuided(drive, blocks, guide, {});
  for (size_t k = 0; k < again.T_w_c.size(); ++k) {
    EXPECT_TRUE(again.T_w_c[k].matrix() == r.T_w_c[k].matrix()) << "keyframe " << k;
  }
}

// With the truth as the guide, the guided pass refines as well as the first, and its loop
// landmarks (measured like the rest) join the blocks of their newer keyframes, the older one
// held fixed when it lies before the block, without pulling the keyframes off.
TEST(BlockRefinement, AGuidedPassFromTheTruthTakesLoopLandmarks) {
  const Drive drive = MakeDrive(36);
  std::mt19937 rng(5);
  std::vector<LoopLandmark> shared;
  for (int b = 30; b < 33; ++b) {  // a = 10-12: before the blocks of 30-32
    const std::vector<LoopLandmark> pair = SharedLandmarks(drive, b - 20, b, &rng);
    shared.insert(shared.end(), pair.begin(), pair.end());
  }
  ASSERT_GT(shared.size(), 50u);
  BatchRefinerOptions blocks;
  blocks.block_keyframes = 8;
  blocks.block_overlap = 2;
  const Result first = Replay(drive, blocks);
  const Result guided = ReplayGuided(drive, blocks, drive.truth, shared);
  const double e_first = MeanPositionError(first.T_w_c, drive.truth);
  const double e_guided = MeanPositionError(guided.T_w_c, drive.truth);
  std::printf("mean position error: first pass %.4f m, guided by the truth %.4f m\n", e_first,
              e_guided);
  // A keyframe in a block's last overlap is free in two blocks: its landmarks join both.
  EXPECT_GE(guided.stats.shared_landmarks, static_cast<long long>(shared.size()));
  EXPECT_LT(e_guided, e_first + 0.002);
  for (int b = 30; b < 33; ++b) {
    EXPECT_LT((guided.T_w_c[static_cast<size_t>(b)].translation() -
               drive.truth[static_cast<size_t>(b)].translation())
                  .norm(),
              0.02)
        << b;
  }
}

TEST(BatchRefinerOptions, BlockKeysAreValidated) {
  BatchRefinerOptions o;
  o.block_keyframes = -1;
  EXPECT_THROW(o.Validate(), InputError);
  o.block_keyframes = 10;
  for (int overlap : {0, 10, 11}) {
    o.block_overlap = overlap;
    try {
      o.Validate();
      ADD_FAILURE() << "overlap " << overlap << " accepted";
    } catch (const OptionError& e) {
      EXPECT_EQ(e.field(), &o.block_overlap);
      EXPECT_EQ(e.other(), &o.block_keyframes);
    }
  }
  o.block_overlap = 9;
  EXPECT_NO_THROW(o.Validate());
  o.block_keyframes = 0;
  o.block_overlap = 0;  // unused with one problem
  EXPECT_NO_THROW(o.Validate());
  o.dense_schur_max_keyframes = -1;
  try {
    o.Validate();
    ADD_FAILURE() << "dense_schur_max_keyframes -1 accepted";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &o.dense_schur_max_keyframes);
  }
}

}  // namespace
}  // namespace stereovo
