#include "synth/euroc_sequence_writer.h"

#include <cctype>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "core/config/text_parsing.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"
#include "synth/pixel_rays.h"
#include "synth/renderer.h"
#include "synth/synthetic_config.h"
#include "synthetic_config_error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

SyntheticSequenceOptions EurocOptions(int frames) {
  SyntheticSequenceOptions o;
  o.format = SyntheticFormat::kEuroc;
  o.frames = frames;
  o.world.seed = 4;
  return o;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  std::string field;
  while (std::getline(in, field, ',')) fields.push_back(field);
  return fields;
}

// The numbers of fields [first, end) of a CSV row.
std::vector<double> Numbers(const std::vector<std::string>& fields, size_t first, size_t end) {
  std::vector<double> x;
  for (size_t k = first; k < end; ++k) {
    double v = 0.0;
    EXPECT_TRUE(ParseFiniteDouble(fields[k], &v)) << fields[k];
    x.push_back(v);
  }
  return x;
}

std::string FileBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// `line` with every number (-?D+(.D+)?(e[-+]?D+)?) replaced by N and runs of spaces by one
// space. (Not std::regex: its headers warn under GCC 12 with the sanitizers.)
std::string NumbersAsN(const std::string& line) {
  auto digits = [&](size_t i) {
    while (i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]))) ++i;
    return i;
  };
  auto is_digit = [&](size_t i) {
    return i < line.size() && std::isdigit(static_cast<unsigned char>(line[i]));
  };
  std::string out;
  for (size_t i = 0; i < line.size();) {
    const size_t start = line[i] == '-' && is_digit(i + 1) ? i + 1 : i;
    if (!is_digit(start)) {
      if (!(line[i] == ' ' && !out.empty() && out.back() == ' ')) out += line[i];
      ++i;
      continue;
    }
    size_t end = digits(start);
    if (end < line.size() && line[end] == '.' && is_digit(end + 1)) end = digits(end + 1);
    if (end < line.size() && line[end] == 'e') {
      size_t exp = end + 1;
      if (exp < line.size() && (line[exp] == '-' || line[exp] == '+')) ++exp;
      if (is_digit(exp)) end = digits(exp);
    }
    out += 'N';
    i = end;
  }
  return out;
}

// A sensor.yaml's lines with the numbers and the comment's text replaced, the spaces collapsed
// and no blank lines at the end (EuRoC's cam0 file has one, its cam1 file none): what must agree
// with EuRoC's own files.
std::vector<std::string> YamlShape(const std::string& path) {
  std::vector<std::string> shape;
  for (std::string line : ReadLines(path)) {
    if (line.rfind("comment:", 0) == 0) line = "comment: C";
    shape.push_back(NumbersAsN(line));
  }
  while (!shape.empty() && shape.back().empty()) shape.pop_back();
  return shape;
}

void ExpectSensorYaml(const std::string& path, const RadtanCamera& c, const Pose& T_BS) {
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_FALSE(lines.empty());
  EXPECT_EQ(lines[0], "%YAML:1.0");
  cv::FileStorage fs(path, cv::FileStorage::READ);
  ASSERT_TRUE(fs.isOpened()) << path;
  EXPECT_EQ(static_cast<std::string>(fs["sensor_type"]), "camera");
  EXPECT_EQ(static_cast<int>(fs["T_BS"]["cols"]), 4);
  EXPECT_EQ(static_cast<int>(fs["T_BS"]["rows"]), 4);
  std::vector<double> data;
  fs["T_BS"]["data"] >> data;
  ASSERT_EQ(data.size(), 16u);
  for (int k = 0; k < 16; ++k) EXPECT_EQ(data[k], T_BS.matrix()(k / 4, k % 4)) << k;
  EXPECT_EQ(static_cast<double>(fs["rate_hz"]), 20.0);
  std::vector<int> resolution;
  fs["resolution"] >> resolution;
  EXPECT_EQ(resolution, (std::vector<int>{752, 480}));
  EXPECT_EQ(static_cast<std::string>(fs["camera_model"]), "pinhole");
  std::vector<double> intrinsics, coefficients;
  fs["intrinsics"] >> intrinsics;
  EXPECT_EQ(intrinsics, (std::vector<double>{c.fx, c.fy, c.cx, c.cy}));
  EXPECT_EQ(static_cast<std::string>(fs["distortion_model"]), "radial-tangential");
  fs["distortion_coefficients"] >> coefficients;
  EXPECT_EQ(coefficients, (std::vector<double>{c.k1, c.k2, c.p1, c.p2}));
}

TEST(SyntheticEurocWriter, WritesTheEurocLayout) {
  test::TempDir dir;
  const SyntheticSequenceOptions o = EurocOptions(3);
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir.path(), o);
  EXPECT_EQ(info.frames, 3);
  EXPECT_EQ(info.sequence_dir, dir / "synthetic_euroc");
  const std::string mav = info.sequence_dir + "/mav0";
  EXPECT_EQ(info.poses_path, mav + "/state_groundtruth_estimate0/data.csv");
  EXPECT_TRUE(fs::exists(mav + "/body.yaml"));
  EXPECT_TRUE(fs::exists(mav + "/state_groundtruth_estimate0/sensor.yaml"));
  const SyntheticRig rig = SyntheticRig::EurocLike();
  ExpectSensorYaml(mav + "/cam0/sensor.yaml", rig.cam0, rig.T_body_cam0);
  ExpectSensorYaml(mav + "/cam1/sensor.yaml", rig.cam1, rig.T_body_cam1);

  // The image lists name the files, 50 ms apart from an epoch-like start.
  const std::vector<int64_t> stamps = EurocTimestamps(3, 20.0);
  EXPECT_EQ(stamps[0], 1403715273262142976);
  EXPECT_EQ(stamps[2] - stamps[1], 50000000);
  for (const std::string cam : {"cam0", "cam1"}) {
    const std::vector<std::string> rows = ReadLines(mav + "/" + cam + "/data.csv");
    ASSERT_EQ(rows.size(), 4u);
    EXPECT_EQ(rows[0], "#timestamp [ns],filename");
    size_t files = 0;
    for (const auto& e : fs::directory_iterator(mav + "/" + cam + "/data"))
      files += e.is_regular_file();
    EXPECT_EQ(files, 3u);
    for (int i = 0; i < 3; ++i) {
      const std::string t = std::to_string(stamps[i]);
      EXPECT_EQ(rows[i + 1], t + "," + t + ".png");
      const cv::Mat image =
          cv::imread(mav + "/" + cam + "/data/" + t + ".png", cv::IMREAD_UNCHANGED);
      ASSERT_FALSE(image.empty());
      EXPECT_EQ(image.type(), CV_8UC1);
      EXPECT_EQ(image.cols, 752);
      EXPECT_EQ(image.rows, 480);
    }
  }

  // The ground truth is the body: the camera path composed with cam0's T_BS, in the z-up world.
  const std::vector<Pose> cam0_path = SyntheticSequencePoses(o);
  const std::vector<std::string> gt = ReadLines(info.poses_path);
  ASSERT_EQ(gt.size(), 4u);
  EXPECT_EQ(gt[0].rfind("#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], ", 0),
            0u);
  EXPECT_EQ(SplitCommas(gt[0]).size(), 17u);
  std::vector<Eigen::Vector3d> positions;
  for (int i = 0; i < 3; ++i) {
    const std::vector<std::string> f = SplitCommas(gt[i + 1]);
    ASSERT_EQ(f.size(), 17u);
    EXPECT_EQ(f[0], std::to_string(stamps[i]));
    const std::vector<double> x = Numbers(f, 1, f.size());
    const Eigen::Quaterniond q(x[3], x[4], x[5], x[6]);
    EXPECT_NEAR(q.norm(), 1.0, 1e-15);
    EXPECT_GE(q.w(), 0.0);
    Pose T_R_B = Pose::Identity();
    T_R_B.linear() = q.toRotationMatrix();
    T_R_B.translation() = Eigen::Vector3d(x[0], x[1], x[2]);
    const Pose expected = EurocWorldFromSynthetic() * cam0_path[i] * rig.T_body_cam0.inverse();
    EXPECT_LT((T_R_B.matrix() - expected.matrix()).norm(), 1e-12) << "frame " << i;
    // The z-up world: the camera (looking along body z) is about 1.4 m above the ground.
    EXPECT_NEAR(x[2], 1.4, 0.4);
    for (int k = 10; k < 16; ++k) EXPECT_EQ(x[k], 0.0);  // biases
    positions.push_back(T_R_B.translation());
  }
  // Velocities: central differences inside, one-sided at the ends.
  auto velocity = [&](int i) {
    const std::vector<double> x = Numbers(SplitCommas(gt[i + 1]), 8, 11);
    return Eigen::Vector3d(x[0], x[1], x[2]);
  };
  EXPECT_LT((velocity(0) - (positions[1] - positions[0]) / 0.05).norm(), 1e-12);
  EXPECT_LT((velocity(1) - (positions[2] - positions[0]) / 0.1).norm(), 1e-12);
  EXPECT_LT((velocity(2) - (positions[2] - positions[1]) / 0.05).norm(), 1e-12);
  EXPECT_GT(velocity(1).norm(), 0.3);
  EXPECT_LT(velocity(1).norm(), 1.5);
}

TEST(SyntheticEurocWriter, SensorYamlHasEurocsShape) {
  const std::string real = test::SharedDataDir() + "/euroc/V1_01_micro/mav0";
  STEREOVO_REQUIRE_SHARED_DATA(real + "/cam0/sensor.yaml");
  test::TempDir dir;
  const SyntheticRig rig = SyntheticRig::EurocLike();
  for (int k = 0; k < 2; ++k) {
    const std::string ours = dir / ("cam" + std::to_string(k) + ".yaml");
    std::ofstream(ours) << FormatEurocCameraYaml(k == 0 ? rig.cam0 : rig.cam1,
                                                 k == 0 ? rig.T_body_cam0 : rig.T_body_cam1, 20.0,
                                                 "synthetic");
    const std::string theirs = real + "/cam" + std::to_string(k) + "/sensor.yaml";
    EXPECT_EQ(YamlShape(ours), YamlShape(theirs)) << FileBytes(ours);
  }
}

TEST(SyntheticEurocWriter, DeterministicAndDistortionTheOnlyDifference) {
  test::TempDir dir;
  SyntheticSequenceOptions o = EurocOptions(2);
  o.name = "a";
  o.image.threads = 1;
  WriteSyntheticSequence(dir.path(), o);
  o.name = "b";
  o.image.threads = 3;
  WriteSyntheticSequence(dir.path(), o);
  o.name = "none";
  o.euroc.distortion = SyntheticDistortion::kNone;
  WriteSyntheticSequence(dir.path(), o);
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(dir / "a")) {
    if (!e.is_regular_file()) continue;
    const std::string rel = fs::relative(e.path(), dir / "a").string();
    EXPECT_EQ(FileBytes(e.path()), FileBytes(dir / ("b/" + rel))) << rel;
    ++files;
  }
  // body.yaml; per camera sensor.yaml, data.csv and 2 images; the ground truth's two files.
  EXPECT_EQ(files, 11u);
  // Without distortion: the same path, body and timestamps; zero coefficients; other pixels.
  for (const std::string rel :
       {"mav0/state_groundtruth_estimate0/data.csv", "mav0/cam0/data.csv"}) {
    EXPECT_EQ(FileBytes(dir / ("a/" + rel)), FileBytes(dir / ("none/" + rel))) << rel;
  }
  cv::FileStorage yaml(dir / "none/mav0/cam1/sensor.yaml", cv::FileStorage::READ);
  std::vector<double> coefficients;
  yaml["distortion_coefficients"] >> coefficients;
  EXPECT_EQ(coefficients, (std::vector<double>{0.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(static_cast<std::string>(yaml["distortion_model"]), "radial-tangential");
  const std::string image = "mav0/cam0/data/" + std::to_string(kEurocFirstTimestampNs) + ".png";
  const cv::Mat radtan = cv::imread(dir / ("a/" + image), cv::IMREAD_UNCHANGED);
  const cv::Mat pinhole = cv::imread(dir / ("none/" + image), cv::IMREAD_UNCHANGED);
  EXPECT_GT(cv::countNonZero(radtan != pinhole), static_cast<int>(radtan.total() / 2));
}

TEST(SyntheticEurocWriter, ReplaysAPoseFileThroughTheStreet) {
  test::TempDir dir;
  std::vector<Pose> poses;
  for (int i = 0; i < 4; ++i) {
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(0.0, 0.0, 10.0 + 0.05 * i);
    poses.push_back(T);
  }
  WriteKittiPoses(dir / "in.txt", poses);
  SyntheticSequenceOptions o = EurocOptions(-1);
  o.trajectory_path = dir / "in.txt";
  const SyntheticSequenceInfo info = WriteSyntheticSequence(dir / "out", o);
  EXPECT_EQ(info.frames, 4);
  const std::vector<std::string> gt = ReadLines(info.poses_path);
  ASSERT_EQ(gt.size(), 5u);
  const std::vector<std::string> f = SplitCommas(gt[4]);
  const std::vector<double> last = Numbers(f, 1, f.size());
  // 15 cm forward along the first camera's z, which is the z-up world's y.
  const Pose T_R_B0 = EurocWorldFromSynthetic() * SyntheticRig::EurocLike().T_body_cam0.inverse();
  EXPECT_NEAR(last[0] - T_R_B0.translation().x(), 0.0, 1e-12);
  EXPECT_NEAR(last[1] - T_R_B0.translation().y(), 0.15, 1e-12);
  EXPECT_NEAR(last[2] - T_R_B0.translation().z(), 0.0, 1e-12);
}

// cam1's images taken 5 ms after cam0's: cam0's images, the timestamps of both and the ground
// truth stay; cam1's are rendered from the rig 5 ms (a tenth of the 20 Hz interval) later.
TEST(SyntheticEurocWriter, TimeOffsetRendersCam1LaterAlongTheFlight) {
  test::TempDir dir;
  SyntheticSequenceOptions o = EurocOptions(2);
  o.png_compression = 0;  // stored: quicker under the sanitizers
  o.name = "exact";
  WriteSyntheticSequence(dir.path(), o);
  o.name = "late";
  o.right_error.time_offset_ms = 5.0;
  WriteSyntheticSequence(dir.path(), o);
  for (const std::string rel : {"mav0/state_groundtruth_estimate0/data.csv", "mav0/cam0/data.csv",
                                "mav0/cam1/data.csv", "mav0/cam1/sensor.yaml"}) {
    EXPECT_EQ(FileBytes(dir / ("exact/" + rel)), FileBytes(dir / ("late/" + rel))) << rel;
  }
  const std::string image = "/data/" + std::to_string(EurocTimestamps(2, 20.0)[1]) + ".png";
  auto read = [&](const std::string& name, const std::string& cam) {
    return cv::imread(dir / (name + "/mav0/" + cam + image), cv::IMREAD_UNCHANGED);
  };
  EXPECT_EQ(cv::countNonZero(read("exact", "cam0") != read("late", "cam0")), 0);
  const cv::Mat late = read("late", "cam1");
  EXPECT_GT(cv::countNonZero(read("exact", "cam1") != late), 1000);
  const std::vector<Pose> poses = SyntheticSequencePoses(o);
  const SyntheticRig rig = o.euroc.rig.WithDistortion(o.euroc.distortion);
  const Pose then = o.right_error.LeftPoseAtRightImage(poses, 1, 1.0 / rig.rate_hz);
  const StereoImages expected =
      RenderRigPair(SyntheticSequenceWorld(o, poses), PixelRays(rig.cam0), PixelRays(rig.cam1),
                    rig.T_cam0_cam1(), poses[1], 1, o.image, &poses[0], 5.0, &then);
  EXPECT_EQ(cv::countNonZero(late != expected.right), 0);
}

TEST(SyntheticEurocOptions, KeysOfTheOtherFormatAreErrors) {
  const auto error = &test::SyntheticConfigError;
  EXPECT_NE(error("  fx: 400\n", SyntheticFormat::kEuroc).find("synth.fx"), std::string::npos);
  EXPECT_NE(error("  max_speed: 20\n", SyntheticFormat::kEuroc).find("synth.max_speed"),
            std::string::npos);
  EXPECT_NE(error("  moving_objects: 3\n", SyntheticFormat::kEuroc).find("synth.moving_objects"),
            std::string::npos);
  EXPECT_NE(error("  flight_speed: 1.2\n", SyntheticFormat::kKitti).find("synth.flight_speed"),
            std::string::npos);
  EXPECT_NE(error("  flight_speed: -1\n", SyntheticFormat::kEuroc).find("synth.flight_speed"),
            std::string::npos);
  EXPECT_NE(error("  courtyard_width: 5\n", SyntheticFormat::kEuroc).find("synth.courtyard_width"),
            std::string::npos);
  EXPECT_NE(
      error("  antialias_samples: 3\n", SyntheticFormat::kEuroc).find("synth.antialias_samples"),
      std::string::npos);
  EXPECT_EQ(error("  flight_speed: 1.2\n  flight_height: 1.0\n  courtyard_depth: 12\n  "
                  "noise_sigma: 2\n",
                  SyntheticFormat::kEuroc),
            "");
}

TEST(SyntheticEurocCommand, WritesAndRejectsBadFlags) {
  test::TempDir dir;
  const std::string bin = test::StereovoBinary();
  std::string out;
  ASSERT_EQ(test::RunShell(bin + " synth --output " + (dir / "root") +
                               " --format euroc --distortion none --frames 2 --seed 4",
                           &out),
            0)
      << out;
  EXPECT_TRUE(fs::exists(dir / "root/synthetic_euroc/mav0/cam1/data.csv"));
  EXPECT_NE(out.find("synthetic_euroc"), std::string::npos) << out;
  for (const auto& [flags, flag] :
       {std::pair<std::string, std::string>{"--distortion none", "--distortion"},
        {"--format euroc --distortion fisheye", "--distortion"},
        {"--format tum", "--format"}}) {
    EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "x") + " --frames 1 " + flags, &out),
              2)
        << flags;
    EXPECT_NE(out.find(flag), std::string::npos) << flags << ": " << out;
  }
  test::WriteTextFile(dir / "kitti.yaml", "%YAML:1.0\nsynth:\n  width: 640\n");
  EXPECT_EQ(test::RunShell(bin + " synth --output " + (dir / "x") +
                               " --format euroc --frames 1 --config " + (dir / "kitti.yaml"),
                           &out),
            2);
  EXPECT_NE(out.find("synth.width"), std::string::npos) << out;
}

}  // namespace
}  // namespace stereovo
