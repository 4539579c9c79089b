// Google Benchmark micro-benchmarks of the hot stages, in ms per iteration.
//
// The frontend benchmarks run on frames 0 and 1 of the shared KITTI clip
// ../shared/data/kitti/sequences/06 (relative to the project root); without the data they are
// skipped with SkipWithError. The backend benchmarks use the synthetic window of the backend
// tests (tests/support/synthetic_scene.h, fixed seed). Everything is single-threaded except
// where noted, and every random choice has a fixed seed.
//
//   build/bin/stereovo_bench [--benchmark_filter=REGEX] [--benchmark_repetitions=3 ...]
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include <benchmark/benchmark.h>
#include <opencv2/imgcodecs.hpp>

#include "backend/sliding_window_optimizer.h"
#include "core/io/euroc_layout.h"
#include "core/io/gray_image.h"
#include "core/io/kitti_layout.h"
#include "core/io/kitti_raw_calib.h"
#include "core/io/png_image.h"
#include "core/io/stereo_rectifier.h"
#include "core/io/trajectory_io.h"
#include "frontend/correspondence_graph.h"
#include "frontend/feature_extractor.h"
#include "frontend/frontend.h"
#include "frontend/map_matcher.h"
#include "frontend/pnp_ransac.h"
#include "frontend/pose_refiner.h"
#include "frontend/stereo_matcher.h"
#include "support/synthetic_scene.h"
#include "synth/options.h"
#include "synth/renderer.h"
#include "synth/sequence_writer.h"
#include "synth/world.h"

namespace stereovo {
namespace {

constexpr uint64_t kSeed = 1;

std::string ClipDir() {
  return (std::filesystem::path(STEREOVO_SOURCE_DIR) / ".." / "shared" / "data" / "kitti" /
          "sequences" / "06")
      .lexically_normal()
      .string();
}

std::string ClipPoses() {
  return (std::filesystem::path(STEREOVO_SOURCE_DIR) / ".." / "shared" / "data" / "kitti" /
          "poses" / "06.txt")
      .lexically_normal()
      .string();
}

// Frames 0 and 1 of the clip, decoded once, with frame 0's stereo features as the map.
struct Clip {
  std::optional<StereoSequence> seq;
  StereoFrame frame0, frame1;
  FrontendOptions options;  // the defaults (configs/kitti.yaml)
  StereoFeatures features0, features1;
  std::vector<MapPoint> map;          // frame 0's stereo points; world = camera 0
  Pose gt_T_c1_w = Pose::Identity();  // ground-truth pose of frame 1 in the world of frame 0
  std::string error;                  // non-empty: the data is unusable
};

const Clip& GetClip() {
  static const Clip clip = [] {
    Clip c;
    const std::string dir = ClipDir();
    std::error_code ec;
    if (!std::filesystem::exists(dir + "/image_0/000001.png", ec)) {
      c.error = "shared KITTI data not found (" + dir + "), benchmark skipped";
      return c;
    }
    try {
      c.seq.emplace(OpenKittiSequence(dir));
      c.frame0 = c.seq->Read(0);
      c.frame1 = c.seq->Read(1);
      const Frontend frontend(c.seq->camera(), c.options);
      c.features0 = frontend.Extract(c.frame0);
      c.features1 = frontend.Extract(c.frame1);
      for (size_t i = 0; i < c.features0.size(); ++i) {
        if (!c.features0.HasDepth(i)) continue;
        MapPoint mp;
        mp.id = static_cast<int>(c.map.size());
        mp.p_w = c.features0.points[i];
        mp.descriptor = c.features0.left.descriptors.row(static_cast<int>(i));
        mp.octave = c.features0.left.keypoints[i].octave;
        c.map.push_back(std::move(mp));
      }
      if (std::filesystem::exists(ClipPoses(), ec)) {
        const std::vector<Pose> gt = ReadKittiPoses(ClipPoses());
        if (gt.size() >= 2) c.gt_T_c1_w = gt[1].inverse() * gt[0];
      } else {
        c.error = "ground truth not found (" + ClipPoses() + "), benchmark skipped";
      }
    } catch (const std::exception& e) {
      c.error = std::string("cannot load the shared KITTI clip: ") + e.what();
    }
    return c;
  }();
  return clip;
}

// Returns the clip, or nullptr after SkipWithError when it is missing.
const Clip* ClipOrSkip(benchmark::State& state) {
  const Clip& clip = GetClip();
  if (!clip.error.empty()) {
    state.SkipWithError(clip.error.c_str());
    return nullptr;
  }
  return &clip;
}

// ---------------------------------------------------------------- frontend, real data

void BM_DecodePair(benchmark::State& state) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  for (auto _ : state) {
    StereoFrame frame = clip->seq->Read(1);
    benchmark::DoNotOptimize(frame.left.data);
    benchmark::DoNotOptimize(frame.right.data);
  }
}
BENCHMARK(BM_DecodePair)->Unit(benchmark::kMillisecond);

// Times StereoRectifier::Rectify of one raw pair.
void RectifyEachIteration(benchmark::State& state, const StereoRectifier& rectifier,
                          const cv::Mat& left, const cv::Mat& right) {
  cv::Mat l, r;
  for (auto _ : state) {
    rectifier.Rectify(left, right, &l, &r);
    benchmark::DoNotOptimize(l.data);
    benchmark::DoNotOptimize(r.data);
  }
}

// The remap of a raw EuRoC pair (752x480, radtan lenses) into the rectified pair, as the
// prefetch workers do it for every frame of a raw rig: one frame of the shared EuRoC clip.
void BM_RectifyEurocPair(benchmark::State& state) {
  const std::string dir = (std::filesystem::path(STEREOVO_SOURCE_DIR) / ".." / "shared" / "data" /
                           "euroc" / "V1_01_micro")
                              .lexically_normal()
                              .string();
  std::error_code ec;
  if (!std::filesystem::exists(dir + "/mav0/cam0/data.csv", ec)) {
    state.SkipWithError(("shared EuRoC clip not found (" + dir + "), benchmark skipped").c_str());
    return;
  }
  const StereoSequence seq = OpenEurocSequence(dir);
  Pose T_bs;
  ReadEurocSensorYaml(dir + "/mav0/cam0/sensor.yaml", &T_bs);
  StereoRig rig;
  Pose T_b_c1;
  rig.cam0 = ReadEurocSensorYaml(dir + "/mav0/cam0/sensor.yaml", &T_bs);
  rig.cam1 = ReadEurocSensorYaml(dir + "/mav0/cam1/sensor.yaml", &T_b_c1);
  rig.T_cam0_cam1 = T_bs.inverse() * T_b_c1;
  const StereoRectifier rectifier(rig, dir);
  const cv::Mat left = ReadGrayImage(seq.left_path(1));
  const cv::Mat right = ReadGrayImage(seq.right_path(1));
  RectifyEachIteration(state, rectifier, left, right);
}
BENCHMARK(BM_RectifyEurocPair)->Unit(benchmark::kMillisecond);

// The remap of an unrectified KITTI raw pair (1392x512, K, D, R_rect, P_rect of the shared day's
// calib_cam_to_cam.txt) into KITTI's rectified 1242x375 pair, as the prefetch workers do it for
// every frame of an _extract drive (the content does not change the cost: a textured image).
void BM_RectifyKittiRawPair(benchmark::State& state) {
  const std::string calib = (std::filesystem::path(STEREOVO_SOURCE_DIR) / ".." / "shared" / "data" /
                             "kitti-raw" / "2011_09_26" / "calib_cam_to_cam.txt")
                                .lexically_normal()
                                .string();
  std::error_code ec;
  if (!std::filesystem::exists(calib, ec)) {
    state.SkipWithError(
        ("shared KITTI raw day not found (" + calib + "), benchmark skipped").c_str());
    return;
  }
  const StereoRig rig = LoadKittiRawCalib(calib);
  const StereoRectifier rectifier(rig, calib);
  cv::Mat left(rig.cam0.height, rig.cam0.width, CV_8U), right(left.size(), CV_8U);
  cv::randu(left, 0, 255);
  cv::randu(right, 0, 255);
  RectifyEachIteration(state, rectifier, left, right);
}
BENCHMARK(BM_RectifyKittiRawPair)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- image codecs

// The files decoded: the left image of KITTI frame 1 as PNG (gray, zlib-compressed with
// matches, Sub filter) and as a JPEG of quality 95 made from it, and a synthetic frame as
// `stereovo synth` writes it (EncodePng at synth.png_compression).
struct ImageFiles {
  std::string kitti_png;
  std::string kitti_jpeg;
  cv::Mat synthetic;  // the rendered left image of frame 1
  std::string synthetic_png;
};

const ImageFiles& GetImageFiles() {
  static const ImageFiles files = [] {
    ImageFiles f;
    std::ifstream in(ClipDir() + "/image_0/000001.png", std::ios::binary);
    f.kitti_png.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (!f.kitti_png.empty()) {
      const cv::Mat kitti = cv::imdecode(std::vector<uchar>(f.kitti_png.begin(), f.kitti_png.end()),
                                         cv::IMREAD_UNCHANGED);
      std::vector<uchar> jpeg;
      cv::imencode(".jpg", kitti, jpeg, {cv::IMWRITE_JPEG_QUALITY, 95});
      f.kitti_jpeg.assign(jpeg.begin(), jpeg.end());
    }
    SyntheticSequenceOptions synth;
    synth.frames = 2;
    const std::vector<Pose> poses = SyntheticSequencePoses(synth);
    const SyntheticWorld world = SyntheticWorld::AlongPath(poses, synth.world);
    f.synthetic = RenderStereoPair(world, synth.camera, poses[1], 1, synth.image, &poses[0]).left;
    f.synthetic_png = EncodePng(f.synthetic, synth.png_compression);
    return f;
  }();
  return files;
}

// Decodes one file held in memory to gray as ReadGrayImage does (DecodeGrayImage), without the
// file read. Counter bytes: file size.
void DecodeBench(benchmark::State& state, const std::string& file) {
  if (file.empty()) {
    state.SkipWithError("shared KITTI data not found, benchmark skipped");
    return;
  }
  const auto* data = reinterpret_cast<const uint8_t*>(file.data());
  for (auto _ : state) {
    std::string error;
    const cv::Mat img = DecodeGrayImage(data, file.size(), &error);
    if (img.empty()) {
      state.SkipWithError(("decode failed: " + error).c_str());
      return;
    }
    benchmark::DoNotOptimize(img.data);
  }
  state.counters["bytes"] = static_cast<double>(file.size());
}

void BM_DecodePngKitti(benchmark::State& state) { DecodeBench(state, GetImageFiles().kitti_png); }
BENCHMARK(BM_DecodePngKitti)->Unit(benchmark::kMillisecond);

void BM_DecodeJpegKitti(benchmark::State& state) { DecodeBench(state, GetImageFiles().kitti_jpeg); }
BENCHMARK(BM_DecodeJpegKitti)->Unit(benchmark::kMillisecond);

void BM_DecodePngSynthetic(benchmark::State& state) {
  DecodeBench(state, GetImageFiles().synthetic_png);
}
BENCHMARK(BM_DecodePngSynthetic)->Unit(benchmark::kMillisecond);

// Encodes the synthetic frame as the sequence writer does. Counter bytes: file size.
void BM_EncodePng(benchmark::State& state) {
  const cv::Mat& image = GetImageFiles().synthetic;
  const int level = SyntheticSequenceOptions().png_compression;
  size_t bytes = 0;
  for (auto _ : state) {
    const std::string png = EncodePng(image, level);
    bytes = png.size();
    benchmark::DoNotOptimize(png.data());
  }
  state.counters["bytes"] = static_cast<double>(bytes);
}
BENCHMARK(BM_EncodePng)->Unit(benchmark::kMillisecond);

// One image (the left one of frame 0), one detector; descriptors included.
void BM_Extract(benchmark::State& state, FeatureType type) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  FeatureOptions options = clip->options.features;
  options.type = type;
  const FeatureExtractor extractor(options);
  size_t n = 0;
  for (auto _ : state) {
    FeatureSet set = extractor.Extract(clip->frame0.left, CameraSide::kLeft);
    n = set.size();
    benchmark::DoNotOptimize(set.keypoints.data());
  }
  state.counters["features"] = static_cast<double>(n);
}
BENCHMARK_CAPTURE(BM_Extract, fast_orb, FeatureType::kFastOrb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Extract, orb, FeatureType::kOrb)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Extract, sift, FeatureType::kSift)->Unit(benchmark::kMillisecond);

// Frontend::Extract of the pair of frame 0: left and right features (in parallel with
// frontend.threads 2, the default, or one after the other with 1) plus stereo matching.
void BM_ExtractPair(benchmark::State& state) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  FrontendOptions options = clip->options;
  options.threads = static_cast<int>(state.range(0));
  const Frontend frontend(clip->seq->camera(), options);
  int with_depth = 0;
  for (auto _ : state) {
    StereoFeatures out = frontend.Extract(clip->frame0);
    with_depth = out.CountWithDepth();
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["with_depth"] = with_depth;
}
BENCHMARK(BM_ExtractPair)
    ->ArgName("threads")
    ->Arg(1)
    ->Arg(2)
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Stereo matching of frame 0 given its extracted (default fast_orb) features: sparse row search
// with sub-pixel refinement (stereo.subpixel_method: align, the default, or parabola), or a dense
// StereoBM / StereoSGBM disparity sampled at the keypoints.
void BM_Stereo(benchmark::State& state, StereoMethod method,
               SubpixelMethod subpixel = SubpixelMethod::kAlign) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  const FeatureExtractor extractor(clip->options.features);
  const FeatureSet left = extractor.Extract(clip->frame0.left, CameraSide::kLeft);
  const FeatureSet right = extractor.Extract(clip->frame0.right, CameraSide::kRight);
  StereoOptions options = clip->options.stereo;
  options.method = method;
  options.subpixel_method = subpixel;
  const StereoMatcher matcher(clip->seq->camera(), options, clip->options.features.binary());
  int with_depth = 0;
  for (auto _ : state) {
    StereoFeatures out = matcher.Match(clip->frame0.left, clip->frame0.right, left, right);
    with_depth = out.CountWithDepth();
    benchmark::DoNotOptimize(out.points.data());
  }
  state.counters["with_depth"] = with_depth;
}
BENCHMARK_CAPTURE(BM_Stereo, sparse, StereoMethod::kSparse)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Stereo, sparse_parabola, StereoMethod::kSparse, SubpixelMethod::kParabola)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Stereo, bm, StereoMethod::kBm)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Stereo, sgbm, StereoMethod::kSgbm)->Unit(benchmark::kMillisecond);

// Frontend::Track of frame 1 against frame 0's stereo points: guided association (widened or
// unguided when the prediction finds too few), clique check, P3P RANSAC and pose refinement.
// `gt`: predicted pose from the ground truth; otherwise the identity (no motion model).
void BM_Track(benchmark::State& state, bool gt) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  const Frontend frontend(clip->seq->camera(), clip->options);
  const Pose predicted = gt ? clip->gt_T_c1_w : Pose::Identity();
  TrackingResult r;
  for (auto _ : state) {
    r = frontend.Track(clip->features1, clip->map, predicted, kSeed);
    benchmark::DoNotOptimize(r.T_c_w.data());
  }
  if (!r.ok) state.SkipWithError(("tracking failed: " + r.failure).c_str());
  state.counters["map"] = static_cast<double>(clip->map.size());
  state.counters["candidates"] = r.candidates;
  state.counters["inliers"] = static_cast<double>(r.inlier_matches.size());
}
BENCHMARK_CAPTURE(BM_Track, identity_prediction, false)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_Track, gt_prediction, true)->Unit(benchmark::kMillisecond);

// The association part alone: guided matching by projection (15 px) from the ground-truth
// prediction, then the greedy-clique consistency check on the matches with depth.
void BM_AssociateGuided(benchmark::State& state) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  const AssociationOptions& a = clip->options.association;
  const StereoCamera& camera = clip->seq->camera();
  size_t matches = 0, clique = 0;
  for (auto _ : state) {
    const std::vector<Match> m = MatchByProjection(camera, clip->map, clip->gt_T_c1_w,
                                                   clip->features1, a.search_radius_px, a.matcher);
    std::vector<Eigen::Vector3d> pa, pb;
    for (const Match& x : m) {
      if (!clip->features1.HasDepth(x.second)) continue;
      pa.push_back(clip->gt_T_c1_w * clip->map[x.first].p_w);
      pb.push_back(clip->features1.points[x.second]);
    }
    const std::vector<int> c = GreedyConsistentClique(pa, pb, a.clique);
    matches = m.size();
    clique = c.size();
    benchmark::DoNotOptimize(c.data());
  }
  state.counters["matches"] = static_cast<double>(matches);
  state.counters["clique"] = static_cast<double>(clique);
}
BENCHMARK(BM_AssociateGuided)->Unit(benchmark::kMillisecond);

// P3P RANSAC (seeded, with the identity as the prior hypothesis) and the robust stereo pose
// refinement on its inliers, on the guided matches of frame 1 against frame 0 (outliers kept).
void BM_PnpRansacRefine(benchmark::State& state) {
  const Clip* clip = ClipOrSkip(state);
  if (!clip) return;
  const StereoCamera& camera = clip->seq->camera();
  const FrontendOptions& o = clip->options;
  const Frontend frontend(camera, o);
  const std::vector<Match> matches =
      MatchByProjection(camera, clip->map, clip->gt_T_c1_w, clip->features1,
                        o.association.search_radius_px, o.association.matcher);
  std::vector<Eigen::Vector3d> p_w;
  std::vector<Eigen::Vector2d> uv;
  std::vector<double> sigma;
  std::vector<PoseObservation> all;
  for (const Match& m : matches) {
    const cv::KeyPoint& kp = clip->features1.left.keypoints[m.second];
    p_w.push_back(clip->map[m.first].p_w);
    uv.emplace_back(kp.pt.x, kp.pt.y);
    sigma.push_back(frontend.Sigma(kp.octave));
    PoseObservation ob;
    ob.p_w = p_w.back();
    ob.uv = uv.back();
    ob.u_right = clip->features1.HasDepth(m.second) ? clip->features1.u_right[m.second] : -1.0;
    ob.sigma_px = sigma.back();
    all.push_back(ob);
  }
  const Pose prior = Pose::Identity();
  int ransac_inliers = 0, refined = 0;
  for (auto _ : state) {
    const PnpResult pnp = SolvePnpRansac(camera, p_w, uv, sigma, o.motion.ransac, kSeed, &prior);
    std::vector<PoseObservation> obs;
    for (size_t k = 0; k < all.size(); ++k) {
      if (pnp.ok && pnp.inliers[k]) obs.push_back(all[k]);
    }
    Pose T = pnp.T_c_w;
    std::vector<bool> inl;
    refined = RefinePose(camera, obs, o.motion.refiner, &T, &inl);
    ransac_inliers = pnp.num_inliers;
    benchmark::DoNotOptimize(T.data());
  }
  state.counters["matches"] = static_cast<double>(matches.size());
  state.counters["ransac_inliers"] = ransac_inliers;
  state.counters["refined_inliers"] = refined;
}
BENCHMARK(BM_PnpRansacRefine)->Unit(benchmark::kMillisecond);

// ---------------------------------------------------------------- backend, synthetic window

const test::Scene& GetScene(int keyframes) {
  static std::vector<std::pair<int, std::unique_ptr<test::Scene>>> scenes;
  for (const auto& s : scenes) {
    if (s.first == keyframes) return *s.second;
  }
  test::SceneSpec spec;  // 400 landmarks, 5 % gross outliers, seed 42
  spec.keyframes = keyframes;
  scenes.emplace_back(keyframes, std::make_unique<test::Scene>(test::MakeScene(spec)));
  return *scenes.back().second;
}

// One sliding-window solve (Optimize, the window defaults) on the perturbed synthetic window,
// without a wall-time budget (stated, though it is the default) so that every iteration does the
// same work whatever the machine load.
void BM_WindowSolve(benchmark::State& state) {
  const test::Scene& scene = GetScene(static_cast<int>(state.range(0)));
  WindowOptimizerOptions options;
  options.max_solver_time_s = 0.0;
  int iterations = 0;
  for (auto _ : state) {
    state.PauseTiming();
    WindowProblem p = scene.initial;
    state.ResumeTiming();
    const WindowSolveSummary s = Optimize(scene.camera, options, &p);
    iterations = s.iterations;
    benchmark::DoNotOptimize(p.keyframes.data());
  }
  state.counters["observations"] = static_cast<double>(scene.initial.observations.size());
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_WindowSolve)->Arg(6)->Arg(8)->ArgName("keyframes")->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace stereovo

BENCHMARK_MAIN();
