#include "core/synth/sequence_writer.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <thread>

#include "core/io/atomic_file.h"
#include "core/io/png_image.h"
#include "core/io/trajectory_io.h"
#include "core/synth/renderer.h"
#include "core/synth/trajectory.h"
#include "core/synth/world.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

void MakeDirs(const std::string& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) ThrowInputError(dir, 0, "cannot create folder: " + ec.message());
}

void WritePng(const std::string& path, const cv::Mat& image, int compression) {
  WriteFileAtomically(path, EncodePng(image, compression));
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
  options.Validate();
  if (options.trajectory_path.empty()) {
    const int frames =
        options.frames > 0 ? options.frames : SyntheticSequenceOptions::kDefaultFrames;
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
  return poses;
}

SyntheticSequenceInfo WriteSyntheticSequence(const std::string& root,
                                             const SyntheticSequenceOptions& options,
                                             const std::function<void(int, int)>& progress) {
  options.Validate();
  const std::vector<Pose> poses = SyntheticSequencePoses(options);
  SyntheticSequenceInfo info;
  info.sequence_dir = root + "/sequences/" + options.name;
  info.poses_path = root + "/poses/" + options.name + ".txt";
  info.frames = static_cast<int>(poses.size());
  const std::string left_dir = info.sequence_dir + "/image_0";
  const std::string right_dir = info.sequence_dir + "/image_1";
  MakeDirs(left_dir);
  MakeDirs(right_dir);
  MakeDirs(root + "/poses");
  CheckWritable(info.sequence_dir + "/calib.txt");

  const SyntheticWorld world = SyntheticWorld::AlongPath(poses, options.world);
  const double interval = options.trajectory.frame_interval;
  WriteFileAtomically(info.sequence_dir + "/calib.txt", FormatKittiCalib(options.camera));
  WriteFileAtomically(info.sequence_dir + "/times.txt", FormatKittiTimes(info.frames, interval));

  const auto start = std::chrono::steady_clock::now();
  // Frame i's PNGs are encoded by a writer thread while frame i + 1 renders; the files are the
  // same bytes as when written in turn. Errors of the writer are rethrown here, in frame order.
  std::thread writer;
  std::exception_ptr writer_error;
  auto finish_writer = [&] {
    if (writer.joinable()) writer.join();
    if (writer_error) std::rethrow_exception(writer_error);
  };
  struct JoinOnExit {
    std::thread* t;
    ~JoinOnExit() {
      if (t->joinable()) t->join();
    }
  } join_on_exit{&writer};
  for (int i = 0; i < info.frames; ++i) {
    StereoImages images = RenderStereoPair(world, options.camera, poses[i], i, options.image,
                                           i > 0 ? &poses[i - 1] : nullptr);
    finish_writer();
    if (progress && i > 0) progress(i, info.frames);
    char name[32];
    std::snprintf(name, sizeof(name), "/%06d.png", i);
    writer = std::thread([&, images = std::move(images), file = std::string(name)] {
      try {
        WritePng(left_dir + file, images.left, options.png_compression);
        WritePng(right_dir + file, images.right, options.png_compression);
      } catch (...) {
        writer_error = std::current_exception();
      }
    });
  }
  finish_writer();
  if (progress && info.frames > 0) progress(info.frames, info.frames);
  info.render_seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Ground truth last, so that a complete poses file means a complete sequence.
  WriteKittiPoses(info.poses_path, poses);
  return info;
}

}  // namespace stereovo
