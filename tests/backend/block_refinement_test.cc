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

Result Replay(const Drive& d, const BatchRefinerOptions& options, bool background = false) {
  WindowOptions window;
  window.size = 5;
  WindowMap map(window, true, [](int) { return 1.0; });
  BlockRefinement refinement(options, background);
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.4);
  std::map<int, int> landmark_of;  // true point -> landmark id
  int next_id = 0;
  Result result;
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
    map.SlideWindow();
    map.AddKeyframe(d.start[k], false, f, tracks);
    refinement.Advance(d.camera, &map);
    result.max_archived = std::max(result.max_archived, map.archive().num_observations());
  }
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

TEST(BlockRefinement, BlocksRefineAsWellAsOneProblemInBoundedMemory) {
  const Drive drive = MakeDrive(36);
  BatchRefinerOptions whole;
  whole.block_keyframes = 0;
  BatchRefinerOptions blocks;
  blocks.block_keyframes = 8;
  blocks.block_overlap = 2;
  const Result one = Replay(drive, whole);
  const Result blocked = Replay(drive, blocks);

  const double before = MeanPositionError(drive.start, drive.truth);
  const double e_one = MeanPositionError(one.T_w_c, drive.truth);
  const double e_blocks = MeanPositionError(blocked.T_w_c, drive.truth);
  std::printf(
      "mean position error: start %.4f m, one problem %.4f m, blocks %.4f m (%d blocks); "
      "archive at most %zu observations (one problem) and %zu (blocks)\n",
      before, e_one, e_blocks, blocked.stats.blocks, one.max_archived, blocked.max_archived);
  EXPECT_EQ(one.stats.blocks, 1);
  EXPECT_EQ(blocked.stats.blocks, 6);  // final up to 6, 12, 18, 24, 30, then the rest
  EXPECT_EQ(blocked.stats.keyframes, 36);
  EXPECT_EQ(blocked.stats.failed_blocks, 0);
  EXPECT_LT(e_one, 0.3 * before);
  EXPECT_LT(e_blocks, 0.3 * before);
  EXPECT_LT(e_blocks, 1.5 * e_one + 0.005);
  EXPECT_TRUE(blocked.T_w_c[0].isApprox(drive.start[0], 0.0));  // the gauge stays
  // The archive holds at most a block, its overlap and what is waiting, not the whole drive.
  EXPECT_LT(blocked.max_archived, one.max_archived / 2);

  // Deterministic, bit for bit, also with the blocks solved on a thread of their own.
  const Result again = Replay(drive, blocks, true);
  for (size_t k = 0; k < again.T_w_c.size(); ++k) {
    EXPECT_TRUE(again.T_w_c[k].matrix() == blocked.T_w_c[k].matrix()) << "keyframe " << k;
  }
}

// The dense and the sparse reduced camera system solve the same problem: the same poses up to
// rounding.
TEST(BlockRefinement, DenseAndSparseSchurAgree) {
  const Drive drive = MakeDrive(20);
  BatchRefinerOptions sparse;
  sparse.block_keyframes = 8;
  sparse.block_overlap = 2;
  sparse.dense_schur_max_keyframes = 0;
  BatchRefinerOptions dense = sparse;
  dense.dense_schur_max_keyframes = 300;
  const Result a = Replay(drive, sparse);
  const Result b = Replay(drive, dense);
  ASSERT_EQ(a.T_w_c.size(), b.T_w_c.size());
  EXPECT_EQ(a.stats.iterations, b.stats.iterations);
  for (size_t k = 0; k < a.T_w_c.size(); ++k) {
    EXPECT_LT((a.T_w_c[k].translation() - b.T_w_c[k].translation()).norm(), 1e-6) << k;
  }
  EXPECT_LT(MeanPositionError(b.T_w_c, drive.truth),
            0.3 * MeanPositionError(drive.start, drive.truth));
}

TEST(BlockRefinement, ARunShorterThanABlockIsOneProblem) {
  const Drive drive = MakeDrive(8);
  const Result r = Replay(drive, BatchRefinerOptions());
  EXPECT_EQ(r.stats.blocks, 1);
  EXPECT_EQ(r.stats.keyframes, 8);
  EXPECT_LT(MeanPositionError(r.T_w_c, drive.truth),
            0.3 * MeanPositionError(drive.start, drive.truth));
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
