#include "synth/sequence_writer.h"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "core/io/atomic_file.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "synth/background_png_writer.h"
#include "synth/courtyard.h"
#include "synth/euroc_sequence_writer.h"
#include "synth/flight_trajectory.h"
#include "synth/highway.h"
#include "synth/renderer.h"
#include "synth/synthetic_config.h"
#include "synth/trajectory.h"

namespace stereovo {

namespace {

SyntheticSequenceInfo WriteKittiSequence(const std::string& root,
                                         const SyntheticSequenceOptions& options,
                                         const std::function<void(int, int)>& progress) {
  const std::vector<Pose> poses = SyntheticSequencePoses(options);
  SyntheticSequenceInfo info;
  const std::string name = options.SequenceName();
  info.sequence_dir = root + "/sequences/" + name;
  info.poses_path = root + "/poses/" + name + ".txt";
  info.frames = static_cast<int>(poses.size());
  const std::string left_dir = info.sequence_dir + "/image_0";
  const std::string right_dir = info.sequence_dir + "/image_1";
  CreateFolders(left_dir);
  CreateFolders(right_dir);
  CreateFolders(root + "/poses");
  CheckWritable(info.sequence_dir + "/calib.txt");

  const SyntheticWorld world = SyntheticSequenceWorld(options, poses);
  const double interval = options.trajectory.frame_interval;
  WriteFileAtomically(info.sequence_dir + "/calib.txt", FormatKittiCalib(options.camera));
  WriteFileAtomically(info.sequence_dir + "/times.txt", FormatKittiTimes(info.frames, interval));

  const auto start = std::chrono::steady_clock::now();
  // Frame i's PNGs are encoded while frame i + 1 renders.
  BackgroundPngWriter writer(options.png_compression);
  std::unique_ptr<FieldPairRays> field_rays;
  if (options.right_error.HasField()) {
    field_rays = std::make_unique<FieldPairRays>(options.camera, options.right_error);
  }
  for (int i = 0; i < info.frames; ++i) {
    const Pose T_w_c_at_right_image = options.right_error.LeftPoseAtRightImage(poses, i, interval);
    StereoImages images = RenderStereoPair(world, options.camera, poses[i], i, options.image,
                                           i > 0 ? &poses[i - 1] : nullptr, options.right_error,
                                           &T_w_c_at_right_image, field_rays.get());
    char file[32];
    std::snprintf(file, sizeof(file), "/%06d.png", i);
    writer.Write(
        {{left_dir + file, std::move(images.left)}, {right_dir + file, std::move(images.right)}});
    if (progress && i > 0) progress(i, info.frames);
  }
  writer.Finish();
  if (progress && info.frames > 0) progress(info.frames, info.frames);
  info.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Ground truth last, so that a complete poses file means a complete sequence.
  WriteKittiPoses(info.poses_path, poses);
  return info;
}

}  // namespace

std::string FormatKittiCalib(const StereoCamera& c) {
  std::string out;
  char line[512];
  for (int k = 0; k < 4; ++k) {
    const double tx = (k % 2 == 1) ? -c.fx * c.baseline : 0.0;
    std::snprintf(line, sizeof(line),
                  "P%d: %.12e %.12e %.12e %.12e %.12e %.12e %.12e %.12e %.12e %.12e %.12e %.12e\n",
                  k, c.fx, 0.0, c.cx, tx, 0.0, c.fy, c.cy, 0.0, 0.0, 0.0, 1.0, 0.0);
    out += line;
  }
  return out;
}

std::string FormatKittiTimes(int frames, double interval) {
  std::string out;
  char line[64];
  for (int i = 0; i < frames; ++i) {
    std::snprintf(line, sizeof(line), "%e\n", i * interval);
    out += line;
  }
  return out;
}

std::vector<Pose> SyntheticSequencePoses(const SyntheticSequenceOptions& options) {
  ValidateSyntheticOptions(options);
  if (options.trajectory_path.empty()) {
    const int frames =
        options.frames > 0 ? options.frames : SyntheticSequenceOptions::kDefaultFrames;
    if (options.format == SyntheticFormat::kEuroc) {
      return GenerateFlightTrajectory(frames, options.world.seed, options.euroc.courtyard,
                                      options.euroc.flight);
    }
    return GenerateSyntheticTrajectory(frames, options.world.seed, options.trajectory);
  }
  std::vector<Pose> poses = ReadKittiPoses(options.trajectory_path);
  if (poses.empty()) ThrowInputError(options.trajectory_path, 0, "no poses");
  if (options.frames > 0) {
    if (static_cast<size_t>(options.frames) > poses.size()) {
      ThrowInputError(options.trajectory_path, 0,
                      "--frames " + std::to_string(options.frames) + " exceeds the " +
                          std::to_string(poses.size()) + " poses in the file");
    }
    poses.resize(options.frames);
  }
  // Relative to the first pose, re-orthonormalised so that the cameras are rigid.
  const Pose first_inv = poses.front().inverse();
  for (Pose& T : poses) {
    Pose rel = first_inv * T;
    rel.linear() = NearestRotation(rel.linear());
    T = rel;
  }
  poses.front() = Pose::Identity();
  if (options.flatten_height) {
    // Camera frames: y points down, z forward; the first camera's y is the vertical.
    for (Pose& T : poses) {
      const Eigen::Vector3d forward = T.linear().col(2);
      const double yaw = std::atan2(forward.x(), forward.z());
      T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitY()).toRotationMatrix();
      T.translation().y() = 0.0;
    }
  }
  return poses;
}

SyntheticWorld SyntheticSequenceWorld(const SyntheticSequenceOptions& options,
                                      const std::vector<Pose>& poses) {
  ValidateSyntheticOptions(options);
  if (options.format == SyntheticFormat::kEuroc && options.trajectory_path.empty()) {
    const SyntheticEurocOptions& e = options.euroc;
    return CourtyardWorld(e.courtyard, FlightLoop(options.world.seed, e.courtyard), e.clearance,
                          options.world.seed);
  }
  if (options.scene == SyntheticSceneKind::kHighway) {
    return HighwayWorld(poses, options.world, options.highway);
  }
  SyntheticWorldOptions world = options.world;
  if (options.format == SyntheticFormat::kEuroc) {
    world.frame_interval = 1.0 / options.euroc.rig.rate_hz;
  }
  return SyntheticWorld::AlongPath(poses, world);
}

SyntheticSequenceInfo WriteSyntheticSequence(const std::string& root,
                                             const SyntheticSequenceOptions& options,
                                             const std::function<void(int, int)>& progress) {
  ValidateSyntheticOptions(options);
  if (options.format == SyntheticFormat::kEuroc) {
    return WriteSyntheticEurocSequence(root, options, progress);
  }
  return WriteKittiSequence(root, options, progress);
}

}  // namespace stereovo
