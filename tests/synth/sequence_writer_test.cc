#include "synth/sequence_writer.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/features2d.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/config/text_parsing.h"
#include "core/geometry/camera.h"
#include "core/io/kitti_calib.h"
#include "core/io/kitti_layout.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "synth/renderer.h"
#include "synth/synthetic_config.h"
#include "synthetic_config_error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

SyntheticSequenceOptions SmallOptions(int frames) {
  SyntheticSequenceOptions o;
  o.frames = frames;
  o.camera.width = 320;
  o.camera.height = 120;
  o.camera.fx = o.camera.fy = 200.0;
  o.camera.cx = 160.0;
  o.camera.cy = 60.0;
  return o;
}

size_t CountFiles(const std::string& dir) {
  size_t n = 0;
  for (const auto& e : fs::directory_iterator(dir)) n += e.is_regular_file() ? 1 : 0;
  return n;
}

TEST(SyntheticSequenceWriter, WritesKittiLayout) {
  test::TempDir dir;
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir.path(), SmallOptions(6));
  EXPECT_EQ(info.frames, 6);
  EXPECT_EQ(info.sequence_dir, dir / "sequences/00");
  EXPECT_EQ(info.poses_path, dir / "poses/00.txt");
  EXPECT_EQ(CountFiles(info.sequence_dir + "/image_0"), 6u);
  EXPECT_EQ(CountFiles(info.sequence_dir + "/image_1"), 6u);
  EXPECT_TRUE(fs::exists(info.sequence_dir + "/image_0/000005.png"));
  const cv::Mat im = cv::imread(info.sequence_dir + "/image_1/000000.png", cv::IMREAD_UNCHANGED);
  EXPECT_EQ(im.type(), CV_8UC1);
  EXPECT_EQ(im.cols, 320);

  const StereoCamera cam = LoadKittiCalib(info.sequence_dir + "/calib.txt");
  EXPECT_NEAR(cam.baseline, 0.54, 1e-9);
  EXPECT_DOUBLE_EQ(cam.fx, 200.0);
  const std::vector<std::string> calib = ReadLines(info.sequence_dir + "/calib.txt");
  ASSERT_EQ(calib.size(), 4u);
  EXPECT_EQ(calib[0].rfind("P0: 2.000000000000e+02 ", 0), 0u) << calib[0];
  EXPECT_EQ(calib[3].rfind("P3: ", 0), 0u);

  const std::vector<std::string> times = ReadLines(info.sequence_dir + "/times.txt");
  ASSERT_EQ(times.size(), 6u);
  EXPECT_EQ(times[0], "0.000000e+00");
  EXPECT_EQ(times[1], "1.000000e-01");

  const std::vector<Pose> poses = ReadKittiPoses(info.poses_path);
  ASSERT_EQ(poses.size(), 6u);
  EXPECT_TRUE(poses[0].isApprox(Pose::Identity(), 1e-12));
  EXPECT_GT(poses[5].translation().z(), 2.0);  // driving forward at >= 5 m/s

  // The project's own reader accepts it.
  const StereoSequence seq = OpenKittiSequence(info.sequence_dir);
  EXPECT_EQ(seq.size(), 6u);
  EXPECT_EQ(seq.timestamps().size(), 6u);
}

TEST(SyntheticSequenceWriter, SameSeedSameFilesDifferentSeedDiffers) {
  test::TempDir dir;
  SyntheticSequenceOptions o = SmallOptions(2);
  o.name = "a";
  WriteSyntheticSequence(dir.path(), o);
  o.name = "b";
  WriteSyntheticSequence(dir.path(), o);
  o.name = "c";
  o.world.seed = 2;
  WriteSyntheticSequence(dir.path(), o);
  auto read = [&](const std::string& name) {
    return cv::imread(dir / ("sequences/" + name + "/image_0/000001.png"), cv::IMREAD_UNCHANGED);
  };
  EXPECT_EQ(cv::countNonZero(read("a") != read("b")), 0);
  EXPECT_GT(cv::countNonZero(read("a") != read("c")), 1000);
}

int OrbCount(const cv::Mat& image) {
  std::vector<cv::KeyPoint> keypoints;
  cv::ORB::create(2000)->detect(image, keypoints);
  return static_cast<int>(keypoints.size());
}

TEST(SyntheticSequenceWriter, ReplaysAPoseFile) {
  test::TempDir dir;
  // A gentle left curve at 8 m/s, starting away from the origin (it is re-based to identity).
  std::vector<Pose> poses;
  for (int i = 0; i < 12; ++i) {
    Pose T = Pose::Identity();
    T.linear() = Eigen::AngleAxisd(-0.01 * i, Eigen::Vector3d::UnitY()).toRotationMatrix();
    T.translation() = Eigen::Vector3d(5.0 - 0.04 * i * i, 0.0, 100.0 + 0.8 * i);
    poses.push_back(T);
  }
  WriteKittiPoses(dir / "in.txt", poses);
  SyntheticSequenceOptions o;  // full KITTI-like resolution
  o.trajectory_path = dir / "in.txt";
  o.frames = 3;
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir / "out", o);
  EXPECT_EQ(info.frames, 3);
  const std::vector<Pose> gt = ReadKittiPoses(info.poses_path);
  ASSERT_EQ(gt.size(), 3u);
  EXPECT_TRUE(gt[0].isApprox(Pose::Identity(), 1e-12));
  const Pose expected = poses[0].inverse() * poses[2];
  EXPECT_LT((gt[2].translation() - expected.translation()).norm(), 1e-5);
  const cv::Mat left = cv::imread(info.sequence_dir + "/image_0/000000.png", cv::IMREAD_GRAYSCALE);
  EXPECT_GT(OrbCount(left), 500);
  // The whole file when --frames is not given; too many frames is an input error.
  o.frames = -1;
  EXPECT_EQ(SyntheticSequencePoses(o).size(), 12u);
  o.frames = 13;
  EXPECT_THROW(SyntheticSequencePoses(o), InputError);
}

TEST(SyntheticSequenceWriter, FlattensAReplayedDrive) {
  test::TempDir dir;
  // A drive that climbs 0.1 m a frame while pitching, rolling and turning.
  std::vector<Pose> poses;
  for (int i = 0; i < 10; ++i) {
    Pose T = Pose::Identity();
    T.linear() = (Eigen::AngleAxisd(-0.02 * i, Eigen::Vector3d::UnitY()) *
                  Eigen::AngleAxisd(0.03 + 0.004 * i, Eigen::Vector3d::UnitX()) *
                  Eigen::AngleAxisd(0.01 * i, Eigen::Vector3d::UnitZ()))
                     .toRotationMatrix();
    T.translation() = Eigen::Vector3d(0.3 * i, -0.1 * i, 1.2 * i);
    poses.push_back(T);
  }
  WriteKittiPoses(dir / "in.txt", poses);
  SyntheticSequenceOptions o;
  o.trajectory_path = dir / "in.txt";
  const std::vector<Pose> plain = SyntheticSequencePoses(o);
  o.flatten_height = true;
  const std::vector<Pose> flat = SyntheticSequencePoses(o);
  ASSERT_EQ(flat.size(), plain.size());
  for (size_t i = 0; i < flat.size(); ++i) {
    const Pose& T = flat[i];
    EXPECT_EQ(T.translation().y(), 0.0) << i;
    EXPECT_EQ(T.translation().x(), plain[i].translation().x()) << i;
    EXPECT_EQ(T.translation().z(), plain[i].translation().z()) << i;
    // Upright (the camera's y stays the vertical) with the plain drive's heading.
    EXPECT_LT((T.linear().col(1) - Eigen::Vector3d::UnitY()).norm(), 1e-12) << i;
    const Eigen::Vector3d f = T.linear().col(2), g = plain[i].linear().col(2);
    EXPECT_NEAR(std::atan2(f.x(), f.z()), std::atan2(g.x(), g.z()), 1e-12) << i;
  }
  EXPECT_GT(std::abs(plain.back().translation().y()), 0.5);  // the plain replay climbs
  // Only a replayed drive can be flattened; the error names the key.
  o.trajectory_path.clear();
  try {
    SyntheticSequencePoses(o);
    ADD_FAILURE() << "no error without a trajectory";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("synth.flatten_height"), std::string::npos) << e.what();
  }
}

TEST(SyntheticSequenceWriter, ReplaysKitti00) {
  const std::string path = test::SharedDataDir() + "/kitti-gt/00.txt";
  STEREOVO_REQUIRE_SHARED_DATA(path);
  SyntheticSequenceOptions o;
  o.trajectory_path = path;
  o.frames = 20;
  const std::vector<Pose> poses = SyntheticSequencePoses(o);
  ASSERT_EQ(poses.size(), 20u);
  const SyntheticWorld world = SyntheticWorld::AlongPath(poses, o.world);
  for (int i : {0, 19}) {
    const StereoImages im = RenderStereoPair(world, o.camera, poses[i], i, o.image);
    const int count = OrbCount(im.left);
    EXPECT_GT(count, 500) << "frame " << i;
    // Not a blank picture: the grey levels spread.
    cv::Scalar mean, stddev;
    cv::meanStdDev(im.left, mean, stddev);
    EXPECT_GT(stddev[0], 20.0);
  }
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// synth.right_time_offset_ms moves only the right images: to those taken from the rig that
// much later along the path; the left images, times.txt, calib.txt and the ground truth stay.
TEST(SyntheticSequenceWriter, TimeOffsetRendersTheRightImagesLaterAlongThePath) {
  test::TempDir dir;
  SyntheticSequenceOptions o = SmallOptions(3);
  o.name = "exact";
  WriteSyntheticSequence(dir.path(), o);
  o.name = "late";
  o.right_error.time_offset_ms = 4.0;
  WriteSyntheticSequence(dir.path(), o);
  for (const std::string file : {"times.txt", "calib.txt"}) {
    EXPECT_EQ(FileBytes(dir / ("sequences/exact/" + file)),
              FileBytes(dir / ("sequences/late/" + file)))
        << file;
  }
  EXPECT_EQ(FileBytes(dir / "poses/exact.txt"), FileBytes(dir / "poses/late.txt"));
  auto read = [&](const std::string& name, const std::string& camera, int frame) {
    return cv::imread(
        dir / ("sequences/" + name + "/" + camera + "/00000" + std::to_string(frame) + ".png"),
        cv::IMREAD_UNCHANGED);
  };
  for (int i = 0; i < 3; ++i) {
    EXPECT_EQ(cv::countNonZero(read("exact", "image_0", i) != read("late", "image_0", i)), 0) << i;
    EXPECT_GT(cv::countNonZero(read("exact", "image_1", i) != read("late", "image_1", i)), 1000)
        << i;
  }
  const std::vector<Pose> poses = SyntheticSequencePoses(o);
  const SyntheticWorld world = SyntheticSequenceWorld(o, poses);
  const Pose then = o.right_error.LeftPoseAtRightImage(poses, 2, o.trajectory.frame_interval);
  const StereoImages expected =
      RenderStereoPair(world, o.camera, poses[2], 2, o.image, &poses[1], o.right_error, &then);
  EXPECT_EQ(cv::countNonZero(read("late", "image_1", 2) != expected.right), 0);
}

std::string ConfigError(const std::string& yaml) { return test::SyntheticConfigError(yaml); }

TEST(SyntheticOptions, RejectsBadKnobsNamingTheKey) {
  EXPECT_NE(ConfigError("  noise_sigma: -1\n").find("synth.noise_sigma"), std::string::npos);
  EXPECT_NE(ConfigError("  frames: 0\n").find("synth.frames"), std::string::npos);
  EXPECT_NE(ConfigError("  exposure_jitter: 2\n").find("synth.exposure_jitter"), std::string::npos);
  EXPECT_NE(ConfigError("  moving_objects: -3\n").find("synth.moving_objects"), std::string::npos);
  EXPECT_NE(ConfigError("  baseline: 0\n").find("synth.baseline"), std::string::npos);
  EXPECT_NE(ConfigError("  max_speed: 1\n").find("synth.max_speed"), std::string::npos);
  EXPECT_NE(ConfigError("  motion_blur: maybe\n").find("synth.motion_blur"), std::string::npos);
  EXPECT_NE(ConfigError("  antialias_samples: 0\n").find("synth.antialias_samples"),
            std::string::npos);
  EXPECT_NE(ConfigError("  antialias_samples: 9\n").find("synth.antialias_samples"),
            std::string::npos);
  EXPECT_EQ(ConfigError("  noise_sigma: 0.5\n  motion_blur: 1\n  width: 640\n"), "");
  SyntheticSequenceOptions o;
  o.frames = 0;
  EXPECT_THROW(WriteSyntheticSequence("/nonexistent-root", o), InputError);
}

TEST(SyntheticCommand, WritesASequenceAndRejectsBadInput) {
  test::TempDir dir;
  test::WriteTextFile(
      dir / "small.yaml",
      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n  moving_objects: 1\n");
  std::string out;
  const std::string bin = test::StereovoBinary();
  EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "root") + " --frames 3 --seed 4 " +
                               "--name 07 --config " + (dir / "small.yaml"),
                           &out),
            0)
      << out;
  EXPECT_EQ(ReadKittiPoses(dir / "root/poses/07.txt").size(), 3u);
  EXPECT_TRUE(fs::exists(dir / "root/sequences/07/image_1/000002.png"));
  EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "x") + " --frames 0", &out), 2);
  EXPECT_NE(out.find("--frames"), std::string::npos) << out;
  test::WriteTextFile(dir / "bad.yaml", "%YAML:1.0\nsynth:\n  noise_sigma: -2\n");
  EXPECT_EQ(test::RunShell(
                bin + " synth --output " + (dir / "x") + " --config " + (dir / "bad.yaml"), &out),
            2);
  EXPECT_NE(out.find("synth.noise_sigma"), std::string::npos) << out;
  EXPECT_EQ(test::RunShell(bin + " synth --frames 2", &out), 2);
  EXPECT_NE(out.find("--output"), std::string::npos) << out;
}

// `stereovo synth` rendering 2 frames of a 160 x 64 image into `dir`/root, with a trailing space
// for more flags.
std::string SmallSynthCommand(const test::TempDir& dir) {
  test::WriteTextFile(dir / "small.yaml",
                      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n");
  return test::StereovoBinary() + " synth --output " + (dir / "root") + " --frames 2 --config " +
         (dir / "small.yaml") + " ";
}

TEST(SyntheticCommand, RightTimeOffsetFlagIsBoundAndChecked) {
  test::TempDir dir;
  test::WriteTextFile(dir / "small.yaml",
                      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n  "
                      "right_time_offset_ms: 70\n");
  const std::string bin = test::StereovoBinary();
  const std::string synth = bin + " synth --output " + (dir / "root") + " --frames 2 ";
  std::string out;
  // A bad value in the configuration is reported by its key (as the file is loaded).
  EXPECT_EQ(
      test::RunShell(synth + "--right-time-offset-ms 2.5 --config " + (dir / "small.yaml"), &out),
      2)
      << out;
  EXPECT_NE(out.find("synth.right_time_offset_ms"), std::string::npos) << out;
  test::WriteTextFile(dir / "small.yaml",
                      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n");
  ASSERT_EQ(
      test::RunShell(synth + "--right-time-offset-ms -2.5 --config " + (dir / "small.yaml"), &out),
      0)
      << out;
  EXPECT_NE(out.find("right images taken 2.5 ms before the left ones"), std::string::npos) << out;
  EXPECT_EQ(test::RunShell(synth + "--right-time-offset-ms 50.5", &out), 2);
  EXPECT_NE(out.find("synth.right_time_offset_ms"), std::string::npos) << out;
  EXPECT_NE(out.find("50"), std::string::npos) << out;
}

TEST(SyntheticCommand, RightFieldFlagIsBoundAndChecked) {
  test::TempDir dir;
  const std::string synth = SmallSynthCommand(dir);
  std::string out;
  ASSERT_EQ(test::RunShell(synth + "--right-field-px 0.85,0.7", &out), 0) << out;
  EXPECT_NE(out.find("right image's columns bent by +0.85 px y^2 +0.7 px -x^2"), std::string::npos)
      << out;
  EXPECT_EQ(out.find("rendered off calib.txt"), std::string::npos) << out;
  EXPECT_EQ(test::RunShell(synth + "--right-field-px 0.5,51", &out), 2) << out;
  EXPECT_NE(out.find("synth.right_field_columns_px"), std::string::npos) << out;
  EXPECT_EQ(test::RunShell(synth + "--right-field-px 0.5", &out), 2) << out;
  test::WriteTextFile(dir / "smooth.yaml",
                      "%YAML:1.0\nsynth:\n  width: 160\n  height: 64\n  fx: 120\n  "
                      "antialias_samples: 3\n  right_field_rows_px: 0.5\n");
  EXPECT_EQ(test::RunShell(test::StereovoBinary() + " synth --output " + (dir / "root2") +
                               " --frames 2 --config " + (dir / "smooth.yaml"),
                           &out),
            2)
      << out;
  EXPECT_NE(out.find("synth.antialias_samples"), std::string::npos) << out;
}

TEST(SyntheticCommand, RepeatRoadsideFlagIsBoundAndChecked) {
  test::TempDir dir;
  const std::string synth = SmallSynthCommand(dir);
  std::string out;
  ASSERT_EQ(test::RunShell(synth + "--repeat-roadside-m 25", &out), 0) << out;
  EXPECT_NE(out.find("roadside repeated every 25 m of road"), std::string::npos) << out;
  EXPECT_EQ(test::RunShell(synth + "--repeat-roadside-m 10", &out), 2) << out;
  EXPECT_NE(out.find("config key 'synth.repeat_roadside_m': must be 0 (off) or within [20"),
            std::string::npos)
      << out;
  EXPECT_EQ(test::RunShell(synth + "--repeat-roadside-m 25 --scene highway", &out), 2) << out;
  EXPECT_NE(out.find("applies to --scene street only"), std::string::npos) << out;
}

}  // namespace
}  // namespace stereovo
