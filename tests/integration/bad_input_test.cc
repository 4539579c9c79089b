// `stereovo run`, `stereovo calib-check` and `stereovo eval` on broken inputs built from a few
// frames of the shared KITTI clip: every case must end with exit status 2 and one line naming the
// file (and line or key), leave no temporary files behind and, when a frame fails mid-run, keep the
// poses so far.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "clip_util.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;
using test::ClipDir;
using test::LeftPath;
using test::RightPath;

constexpr int kFrames = 10;
const char kIdentityPose[] = "1 0 0 0 0 1 0 0 0 0 1 0\n";

class BadInputTest : public ::testing::Test {
 protected:
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(ClipDir());
    seq_ = dir_ / "seq";
    out_dir_ = dir_ / "out";
    output_ = out_dir_ + "/traj.txt";
    test::MakeSequence(seq_, test::Range(0, kFrames));
    fs::create_directories(out_dir_);
  }

  int Run(const std::string& extra, std::string* out) const {
    return test::RunShell(test::StereovoBinary() + " run --sequence " + seq_ + " --output " +
                              output_ + " --mode pnp " + extra,
                          out);
  }

  // Checks a failed command: status 2, exactly one non-warning line, an error naming every
  // needle, and no temporary file left in the output or sequence folder.
  void ExpectOneLineError(int status, const std::string& command, const std::string& out,
                          const std::vector<std::string>& needles) const {
    EXPECT_EQ(status, 2) << out;
    const std::vector<std::string> lines = test::NonWarningLines(out);
    ASSERT_EQ(lines.size(), 1u) << "expected a one-line message:\n" << out;
    EXPECT_EQ(lines[0].rfind("stereovo " + command + ": error: ", 0), 0u) << lines[0];
    for (const std::string& needle : needles) {
      EXPECT_NE(lines[0].find(needle), std::string::npos) << "'" << needle << "' not in\n" << out;
    }
    EXPECT_TRUE(test::TempFilesIn(out_dir_).empty()) << test::TempFilesIn(out_dir_)[0];
    EXPECT_TRUE(test::TempFilesIn(seq_).empty());
  }

  // Runs and expects a one-line error that names the needles, with no output file written.
  void ExpectRejected(const std::string& extra, const std::vector<std::string>& needles) const {
    std::string out;
    const int status = Run(extra, &out);
    ExpectOneLineError(status, "run", out, needles);
    EXPECT_FALSE(fs::exists(output_)) << "no trajectory expected when the input is rejected";
  }

  // Replaces line `line` (1-based) of calib.txt.
  void SetCalibLine(int line, const std::string& text) const {
    std::vector<std::string> lines;
    std::ifstream in(seq_ + "/calib.txt");
    for (std::string l; std::getline(in, l);) lines.push_back(l);
    ASSERT_GE(lines.size(), static_cast<size_t>(line));
    lines[line - 1] = text;
    std::string content;
    for (const std::string& l : lines) content += l + "\n";
    test::WriteFile(seq_ + "/calib.txt", content);
  }

  // Expects a run that stops at frame `bad_frame` with a message naming `file`, and a trajectory
  // holding exactly the poses of the frames before it.
  void ExpectStopsAt(int bad_frame, const std::string& file, const std::string& why) const {
    std::string out;
    const int status = Run("", &out);
    ExpectOneLineError(status, "run", out, {file, why});
    const test::PoseFile poses = test::ParsePoseFile(output_);
    ASSERT_TRUE(poses.exists) << "the trajectory so far must be written\n" << out;
    EXPECT_TRUE(poses.complete);
    EXPECT_EQ(poses.rows.size(), static_cast<size_t>(bad_frame));
  }

  test::TempDir dir_;
  std::string seq_;
  std::string out_dir_;
  std::string output_;
};

TEST_F(BadInputTest, MissingSequenceFolder) {
  std::string out;
  const std::string missing = dir_ / "no_such_sequence";
  const int status = test::RunShell(test::StereovoBinary() + " run --sequence " + missing +
                                        " --output " + output_ + " --mode pnp",
                                    &out);
  ExpectOneLineError(status, "run", out, {missing, "does not exist"});
  EXPECT_FALSE(fs::exists(output_));
}

TEST_F(BadInputTest, MissingLeftImageFolder) {
  fs::remove_all(seq_ + "/image_0");
  ExpectRejected("", {seq_ + "/image_0", "missing image folder"});
}

TEST_F(BadInputTest, MissingRightImageFolder) {
  fs::remove_all(seq_ + "/image_1");
  ExpectRejected("", {seq_ + "/image_1", "missing image folder"});
}

TEST_F(BadInputTest, LeftAndRightCountsDiffer) {
  fs::remove(RightPath(seq_, kFrames - 1));
  ExpectRejected("", {seq_, "image_0 has 10", "image_1 has 9"});
}

TEST_F(BadInputTest, GapInNumbering) {
  fs::remove(LeftPath(seq_, 4));
  fs::remove(RightPath(seq_, 4));
  ExpectRejected("", {"image_0", "gap in the frame numbering", "expected frame 4", "000005.png"});
}

TEST_F(BadInputTest, ImageNameWithAHugeNumber) {
  const std::string name = seq_ + "/image_0/123456789012345678901234.png";
  fs::copy_file(LeftPath(seq_, 0), name);
  ExpectRejected("", {name, "not a frame number"});
}

TEST_F(BadInputTest, CalibMissing) {
  fs::remove(seq_ + "/calib.txt");
  ExpectRejected("", {seq_ + "/calib.txt", "missing"});
}

TEST_F(BadInputTest, CalibWithElevenNumbers) {
  SetCalibLine(2, "P1: 7.07e+02 0 6.01e+02 -3.79e+02 0 7.07e+02 1.83e+02 0 0 0 1");
  ExpectRejected("", {seq_ + "/calib.txt:2", "12 numbers", "found 11"});
}

TEST_F(BadInputTest, CalibWithText) {
  SetCalibLine(1, "P0: 7.07e+02 0 6.01e+02 0 0 focal 1.83e+02 0 0 0 1 0");
  ExpectRejected("", {seq_ + "/calib.txt:1", "'focal'"});
}

TEST_F(BadInputTest, CalibWithZeroFocalLength) {
  SetCalibLine(1, "P0: 0 0 6.01e+02 0 0 7.07e+02 1.83e+02 0 0 0 1 0");
  ExpectRejected("", {seq_ + "/calib.txt:1", "focal length"});
}

TEST_F(BadInputTest, CalibWithNonNegativeBaselineTerm) {
  for (const char* p13 : {"0", "3.79e+02"}) {
    SetCalibLine(2,
                 std::string("P1: 7.07e+02 0 6.01e+02 ") + p13 + " 0 7.07e+02 1.83e+02 0 0 0 1 0");
    ExpectRejected("", {seq_ + "/calib.txt:2", "P1[0,3] must be negative"});
  }
}

TEST_F(BadInputTest, TimesWithText) {
  test::WriteFile(seq_ + "/times.txt", "0.0\n0.1\nlater\n0.3\n");
  ExpectRejected("", {seq_ + "/times.txt:3", "finite number"});
}

TEST_F(BadInputTest, ZeroBytePngInTheMiddle) {
  test::WriteFile(LeftPath(seq_, 4), "");
  ExpectStopsAt(4, LeftPath(seq_, 4), "empty");
}

TEST_F(BadInputTest, TruncatedPngInTheMiddle) {
  const std::string png = test::ReadFile(RightPath(seq_, 6));
  ASSERT_GT(png.size(), 1000u);
  test::WriteFile(RightPath(seq_, 6), png.substr(0, png.size() / 2));
  ExpectStopsAt(6, RightPath(seq_, 6), "truncated");
}

TEST_F(BadInputTest, CorruptPngInTheMiddle) {
  std::string png = test::ReadFile(LeftPath(seq_, 5));
  ASSERT_GT(png.size(), 6000u);
  for (size_t k = 5000; k < 5100; ++k) png[k] = static_cast<char>(png[k] ^ 0x55);
  test::WriteFile(LeftPath(seq_, 5), png);
  ExpectStopsAt(5, LeftPath(seq_, 5), "corrupt PNG");
}

TEST_F(BadInputTest, UndecodableImageInTheMiddle) {
  // A PGM header with no pixels under a .png name: the PGM reader finds no pixels.
  test::WriteFile(LeftPath(seq_, 7), "P5\n10 10\n255\n");
  ExpectStopsAt(7, LeftPath(seq_, 7), "cannot decode");
}

TEST_F(BadInputTest, MixedExtensionsInACameraFolder) {
  // One frame stored as JPEG among PNGs: the folder is rejected before any frame is processed.
  const cv::Mat left = cv::imread(LeftPath(seq_, 3), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(left.empty());
  ASSERT_TRUE(cv::imwrite(seq_ + "/image_0/000003.jpg", left));
  fs::remove(LeftPath(seq_, 3));
  ExpectRejected("", {seq_ + "/image_0", "different extensions", ".jpg: 1 file", ".png: 9 files"});
}

class BadJpegInputTest : public BadInputTest {
 protected:
  void SetUp() override {
    STEREOVO_REQUIRE_SHARED_DATA(ClipDir());
    BadInputTest::SetUp();
    fs::remove_all(seq_);
    test::MakeJpegSequence(seq_, test::Range(0, kFrames), 95);
  }
  std::string JpegPath(const char* side, int i) const {
    char name[32];
    std::snprintf(name, sizeof(name), "/%s/%06d.jpg", side, i);
    return seq_ + name;
  }
};

TEST_F(BadJpegInputTest, TruncatedJpegInTheMiddle) {
  const std::string path = JpegPath("image_1", 6);
  const std::string jpeg = test::ReadFile(path);
  ASSERT_GT(jpeg.size(), 1000u);
  test::WriteFile(path, jpeg.substr(0, jpeg.size() / 2));
  ExpectStopsAt(6, path, "Premature end of JPEG file");
}

TEST_F(BadJpegInputTest, CorruptJpegInTheMiddle) {
  const std::string path = JpegPath("image_0", 5);
  std::string jpeg = test::ReadFile(path);
  ASSERT_GT(jpeg.size(), 6000u);
  for (size_t k = 5000; k < 5100; ++k) jpeg[k] = static_cast<char>(jpeg[k] ^ 0x55);
  test::WriteFile(path, jpeg);
  ExpectStopsAt(5, path, "corrupt JPEG");
}

TEST_F(BadJpegInputTest, ZeroByteJpegInTheMiddle) {
  test::WriteFile(JpegPath("image_0", 2), "");
  ExpectStopsAt(2, JpegPath("image_0", 2), "empty");
}

TEST_F(BadInputTest, LeftRightSizeMismatchInFirstPair) {
  const cv::Mat right = cv::imread(RightPath(seq_, 0), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(right.empty());
  ASSERT_TRUE(cv::imwrite(RightPath(seq_, 0), right(cv::Rect(0, 0, right.cols - 10, right.rows))));
  ExpectRejected("", {RightPath(seq_, 0), "differs from the left image"});
}

TEST_F(BadInputTest, SizeMismatchInTheMiddle) {
  const cv::Mat right = cv::imread(RightPath(seq_, 3), cv::IMREAD_UNCHANGED);
  ASSERT_FALSE(right.empty());
  cv::Mat half;
  cv::resize(right, half, cv::Size(right.cols / 2, right.rows / 2));
  ASSERT_TRUE(cv::imwrite(RightPath(seq_, 3), half));
  ExpectStopsAt(3, RightPath(seq_, 3), "differs from the sequence");
}

TEST_F(BadInputTest, ConfigWithUnknownKey) {
  const std::string config = dir_ / "typo.yaml";
  test::WriteFile(config, "features:\n  max_featurs: 500\n");
  ExpectRejected("--config " + config, {config, "features.max_featurs", "unknown key"});
}

TEST_F(BadInputTest, ConfigWithWrongType) {
  const std::string config = dir_ / "type.yaml";
  test::WriteFile(config, "features:\n  max_features: many\n");
  ExpectRejected("--config " + config, {config, "features.max_features", "integer"});
}

TEST_F(BadInputTest, ConfigWithOutOfRangeValue) {
  const std::string config = dir_ / "range.yaml";
  test::WriteFile(config, "frontend:\n  threads: 3\n");
  ExpectRejected("--config " + config, {config, "frontend.threads", "must be 1 or 2"});
}

TEST_F(BadInputTest, ConfigWindowSolvedLessOftenThanItsSize) {
  const std::string config = dir_ / "solve_every.yaml";
  test::WriteFile(config, "window:\n  size: 4\n  solve_every: 4\n");
  ExpectRejected("--config " + config, {config, "window.solve_every", "window.size - 1"});
}

TEST_F(BadInputTest, ConfigIntegerBeyondIntRange) {
  const std::string config = dir_ / "huge.yaml";
  test::WriteFile(config, "features:\n  max_features: 1.0e+12\n");
  ExpectRejected("--config " + config, {config, "features.max_features", "out of range"});
}

TEST_F(BadInputTest, ConfigStringWithANewline) {
  const std::string config = dir_ / "newline.yaml";
  test::WriteFile(config, "features:\n  type: \"orb\\nsift\"\n");
  ExpectRejected("--config " + config, {config, "features.type", "got 'orb\\nsift'"});
}

TEST_F(BadInputTest, ConfigWithAnEmptyKey) {
  // Found by config_fuzzer: OpenCV's YAML parser threw std::length_error (exit 1).
  const std::string config = dir_ / "empty_key.yaml";
  test::WriteFile(config, "odometry:\n  mode: pnp\n  : pnp\n");
  ExpectRejected("--config " + config, {config, "not valid YAML"});
}

TEST_F(BadInputTest, ConfigThatIsNotYaml) {
  const std::string config = dir_ / "broken.yaml";
  test::WriteFile(config, "features: [1, 2\n  : :\n");
  ExpectRejected("--config " + config, {config});
}

TEST_F(BadInputTest, UnwritableOutputFailsBeforeProcessing) {
  std::string out;
  const std::string output = "/nonexistent/dir/out.txt";
  const int status = test::RunShell(
      test::StereovoBinary() + " run --sequence " + seq_ + " --output " + output + " --mode pnp",
      &out);
  ExpectOneLineError(status, "run", out, {output, "cannot write"});
  EXPECT_EQ(out.find("frames in"), std::string::npos) << "no frame may be processed\n" << out;
}

TEST_F(BadInputTest, BadFrameRangeArguments) {
  ExpectRejected("--first 1e300", {"--first", "integer", "1e300"});
  ExpectRejected("--first abc", {"--first", "integer", "abc"});
  ExpectRejected("--first 3 --last 2", {"--last must be in [3, 9]"});
  ExpectRejected("--first 10", {"--first must be in [0, 9]"});
}

TEST_F(BadInputTest, LayoutArgumentsThatDoNotFitTheFolder) {
  // A KITTI folder has no body frame and takes no camchain; a forced layout it does not have
  // names what is missing.
  ExpectRejected("--frame body", {"--frame body", "no body frame"});
  ExpectRejected("--rig " + dir_ / "camchain.yaml", {"--rig", "kitti"});
  ExpectRejected("--layout euroc", {seq_ + "/cam0/sensor.yaml", "missing"});
  ExpectRejected("--layout rig", {seq_ + "/camchain.yaml", "missing"});
}

TEST_F(BadInputTest, OutputPathIsAFolder) {
  std::string out;
  const int status = test::RunShell(
      test::StereovoBinary() + " run --sequence " + seq_ + " --output " + out_dir_ + " --mode pnp",
      &out);
  ExpectOneLineError(status, "run", out, {out_dir_, "directory"});
}

// calib-check reads its inputs as run does, and rejects a bad --json before any frame runs.
class BadCalibCheckInputTest : public BadInputTest {
 protected:
  void ExpectCalibCheckRejects(const std::string& args, const std::vector<std::string>& needles) {
    std::string out;
    const int status = test::RunShell(test::StereovoBinary() + " calib-check " + args, &out);
    ExpectOneLineError(status, "calib-check", out, needles);
    EXPECT_EQ(out.find("verdict"), std::string::npos) << "no check may be reported\n" << out;
    EXPECT_FALSE(fs::exists(json_)) << "no JSON expected when the input is rejected";
  }
  std::string json_ = out_dir_ + "/check.json";
};

TEST_F(BadCalibCheckInputTest, MissingSequenceFolder) {
  const std::string missing = dir_ / "no_such_sequence";
  ExpectCalibCheckRejects("--sequence " + missing + " --json " + json_,
                          {missing, "does not exist"});
}

TEST_F(BadCalibCheckInputTest, UnwritableJsonFailsBeforeProcessing) {
  const std::string json = "/nonexistent/dir/check.json";
  ExpectCalibCheckRejects("--sequence " + seq_ + " --json " + json, {json, "cannot write"});
  ExpectCalibCheckRejects("--sequence " + seq_ + " --json " + out_dir_, {out_dir_, "directory"});
}

TEST_F(BadCalibCheckInputTest, UnwritableConfigFailsBeforeProcessing) {
  const std::string config = "/nonexistent/dir/rig.yaml";
  ExpectCalibCheckRejects("--sequence " + seq_ + " --json " + json_ + " --write-config " + config,
                          {config, "cannot write"});
}

TEST_F(BadCalibCheckInputTest, BadConfig) {
  const std::string config = dir_ / "typo.yaml";
  test::WriteFile(config, "features:\n  max_featurs: 500\n");
  ExpectCalibCheckRejects("--sequence " + seq_ + " --config " + config + " --json " + json_,
                          {config, "features.max_featurs", "unknown key"});
}

TEST_F(BadCalibCheckInputTest, BrokenCalibrationAndFrameRange) {
  ExpectCalibCheckRejects("--sequence " + seq_ + " --last 10 --json " + json_,
                          {"--last must be in [0, 9]"});
  SetCalibLine(1, "P0: 0 0 6.01e+02 0 0 7.07e+02 1.83e+02 0 0 0 1 0");
  ExpectCalibCheckRejects("--sequence " + seq_ + " --json " + json_,
                          {seq_ + "/calib.txt:1", "focal length"});
}

TEST_F(BadCalibCheckInputTest, BadFrameMidRunWritesNoJson) {
  test::WriteFile(LeftPath(seq_, 4), "");
  ExpectCalibCheckRejects("--sequence " + seq_ + " --json " + json_ + " --output " + output_,
                          {LeftPath(seq_, 4), "empty", "the 4 poses before it are in " + output_});
  EXPECT_EQ(test::ParsePoseFile(output_).rows.size(), 4u);
}

class BadPoseFileTest : public BadInputTest {
 protected:
  void ExpectEvalRejects(const std::string& gt_content, const std::string& needle) {
    std::string est;
    std::string gt = gt_content;
    for (int i = 0; i < 3; ++i) est += kIdentityPose;
    test::WriteFile(out_dir_ + "/est.txt", est);
    test::WriteFile(out_dir_ + "/gt.txt", gt);
    std::string out;
    const int status =
        test::RunShell(test::StereovoBinary() + " eval --gt " + out_dir_ + "/gt.txt --est " +
                           out_dir_ + "/est.txt --json " + out_dir_ + "/m.json",
                       &out);
    ExpectOneLineError(status, "eval", out, {out_dir_ + "/gt.txt:2", needle});
    EXPECT_FALSE(fs::exists(out_dir_ + "/m.json"));
  }
};

TEST_F(BadPoseFileTest, ShortLine) {
  ExpectEvalRejects(std::string(kIdentityPose) + "1 0 0 0 0 1 0 0 0 0 1\n" + kIdentityPose,
                    "found 11");
}

TEST_F(BadPoseFileTest, Text) {
  ExpectEvalRejects(std::string(kIdentityPose) + "1 0 0 x 0 1 0 0 0 0 1 0\n" + kIdentityPose,
                    "'x'");
}

TEST_F(BadPoseFileTest, NaN) {
  ExpectEvalRejects(std::string(kIdentityPose) + "1 0 0 nan 0 1 0 0 0 0 1 0\n" + kIdentityPose,
                    "'nan'");
}

}  // namespace
}  // namespace stereovo
