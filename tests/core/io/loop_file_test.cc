#include "core/io/loop_file.h"

#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/config/text_parsing.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

const std::string kHeader =
    "# stereovo loops v1\n# kf_a kf_b frame_a frame_b inliers ratio tx ty tz qx qy qz qw\n";

// The message of the InputError `f` throws, or "" when it throws none.
template <typename F>
std::string InputErrorOf(F f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

LoopFileEntry Loop(int kf_a, int kf_b, int frame_a, int frame_b, int inliers, double ratio,
                   const Eigen::Quaterniond& q, const Eigen::Vector3d& t) {
  LoopFileEntry e;
  e.keyframe_a = kf_a;
  e.keyframe_b = kf_b;
  e.frame_a = frame_a;
  e.frame_b = frame_b;
  e.inliers = inliers;
  e.inlier_ratio = ratio;
  e.T_a_b = Pose::Identity();
  e.T_a_b.linear() = q.normalized().toRotationMatrix();
  e.T_a_b.translation() = t;
  return e;
}

// Loops whose numbers need all 17 digits: thirds, sevenths, a denormal-sized and a huge value.
std::vector<LoopFileEntry> SampleLoops() {
  return {Loop(0, 3, 0, 41, 57, 1.0 / 7.0, Eigen::Quaterniond(0.9, 0.1, -0.3, 0.2),
               Eigen::Vector3d(1.0 / 3.0, -2.0 / 3.0, 123.456789012345678)),
          Loop(12, 480, 37, 1499, 1, 1.0,
               // qw < 0: written with the opposite sign (the same rotation).
               Eigen::Quaterniond(-0.2, 0.7, 0.1, -0.6), Eigen::Vector3d(1e-300, -4.9e-324, 0.0)),
          Loop(2, 1000000, 7, 2147483647, 2147483647, 0.5 + 1e-16,
               Eigen::Quaterniond(0.0, 0.0, 1.0, 0.0), Eigen::Vector3d(1e300, -0.1, 0.2))};
}

// The loops file with `lines` after the header.
std::string WriteWithHeader(const test::TempDir& dir, const std::string& lines) {
  const std::string path = dir / "loops.txt";
  test::WriteTextFile(path, kHeader + lines);
  return path;
}

TEST(LoopFile, RoundTripKeepsIdsRatioAndTranslationBitExact) {
  test::TempDir dir;
  const std::vector<LoopFileEntry> loops = SampleLoops();
  const std::string path = dir / "loops.txt";
  WriteLoopFile(path, loops);
  const std::vector<LoopFileEntry> back = ReadLoopFile(path);
  ASSERT_EQ(back.size(), loops.size());
  for (size_t i = 0; i < loops.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(back[i].keyframe_a, loops[i].keyframe_a);
    EXPECT_EQ(back[i].keyframe_b, loops[i].keyframe_b);
    EXPECT_EQ(back[i].frame_a, loops[i].frame_a);
    EXPECT_EQ(back[i].frame_b, loops[i].frame_b);
    EXPECT_EQ(back[i].inliers, loops[i].inliers);
    // Bit for bit: EXPECT_EQ on doubles compares with ==.
    EXPECT_EQ(back[i].inlier_ratio, loops[i].inlier_ratio);
    for (int k = 0; k < 3; ++k) {
      EXPECT_EQ(back[i].T_a_b.translation()[k], loops[i].T_a_b.translation()[k]) << k;
    }
    // The rotation goes through a quaternion: equal to rounding.
    EXPECT_LT((back[i].T_a_b.linear() - loops[i].T_a_b.linear()).cwiseAbs().maxCoeff(), 1e-15);
    EXPECT_EQ(back[i].T_a_b.matrix().row(3), Eigen::RowVector4d(0, 0, 0, 1));
  }
  // The quaternion's numbers in the text are the doubles of the rotation's quaternion (qw >= 0).
  const std::vector<std::string> lines = ReadLines(path);
  ASSERT_EQ(lines.size(), 2 + loops.size());
  EXPECT_EQ(lines[0] + "\n" + lines[1] + "\n", kHeader);
  for (size_t i = 0; i < loops.size(); ++i) {
    Eigen::Quaterniond q(loops[i].T_a_b.linear());
    if (q.w() < 0.0) q.coeffs() = -q.coeffs();
    const std::vector<std::string> tokens = SplitWhitespace(lines[2 + i]);
    ASSERT_EQ(tokens.size(), 13u);
    EXPECT_EQ(std::strtod(tokens[9].c_str(), nullptr), q.x());
    EXPECT_EQ(std::strtod(tokens[10].c_str(), nullptr), q.y());
    EXPECT_EQ(std::strtod(tokens[11].c_str(), nullptr), q.z());
    EXPECT_EQ(std::strtod(tokens[12].c_str(), nullptr), q.w());
    EXPECT_GE(q.w(), 0.0);
  }
  EXPECT_EQ(ReadFileText(path), FormatLoopFile(loops));
}

TEST(LoopFile, HeaderOnlyIsNoLoops) {
  test::TempDir dir;
  const std::string path = dir / "none.txt";
  WriteLoopFile(path, {});
  EXPECT_EQ(ReadFileText(path), kHeader);
  EXPECT_TRUE(ReadLoopFile(path).empty());
  // Blank lines, comments, CRLF ends and spaces after the header are fine too.
  test::WriteTextFile(path, "# stereovo loops v1  \r\n\n# a note\n\n");
  EXPECT_TRUE(ReadLoopFile(path).empty());
}

TEST(LoopFile, ReadsAHandWrittenLine) {
  test::TempDir dir;
  // 90 degrees about y, written with a norm 4e-7 off 1 (normalized on reading).
  const std::string path = WriteWithHeader(
      dir, "\n# first loop\n4 9 12 40 88 0.25 1.5 -2 3e-1 0 0.7071071 0 0.7071071\n");
  const std::vector<LoopFileEntry> loops = ReadLoopFile(path);
  ASSERT_EQ(loops.size(), 1u);
  EXPECT_EQ(loops[0].keyframe_a, 4);
  EXPECT_EQ(loops[0].keyframe_b, 9);
  EXPECT_EQ(loops[0].frame_a, 12);
  EXPECT_EQ(loops[0].frame_b, 40);
  EXPECT_EQ(loops[0].inliers, 88);
  EXPECT_EQ(loops[0].inlier_ratio, 0.25);
  EXPECT_EQ(loops[0].T_a_b.translation(), Eigen::Vector3d(1.5, -2.0, 0.3));
  const Eigen::Matrix3d expected =
      Eigen::AngleAxisd(M_PI / 2.0, Eigen::Vector3d::UnitY()).toRotationMatrix();
  EXPECT_LT((loops[0].T_a_b.linear() - expected).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(LoopFile, EachMalformedLineIsAnInputErrorNamingFileAndLine) {
  test::TempDir dir;
  const std::string good = "1 2 10 20 30 0.5 0 0 0 0 0 0 1\n";
  struct Case {
    std::string line;
    std::string message;
  };
  const std::vector<Case> cases = {
      {"1 2 10 20 30 0.5 0 0 0 0 0 1", "13 columns"},
      {"1 2 10 20 30 0.5 0 0 0 0 0 0 1 7", "found 14"},
      {"one 2 10 20 30 0.5 0 0 0 0 0 0 1", "kf_a is not an integer: 'one'"},
      {"1 2 10.0 20 30 0.5 0 0 0 0 0 0 1", "frame_a is not an integer: '10.0'"},
      {"1 2 10 20 99999999999 0.5 0 0 0 0 0 0 1", "inliers is not an integer"},
      {"1 2 10 20 30 0.5 nan 0 0 0 0 0 1", "not a finite number: 'nan'"},
      {"1 2 10 20 30 inf 0 0 0 0 0 0 1", "not a finite number: 'inf'"},
      {"1 2 10 20 30 0.5 0 0 0 0 0 0 x", "not a finite number: 'x'"},
      {"1 2 10 20 30 0.5 0 0 0 0 0 0 1.00001", "not a unit quaternion"},
      {"1 2 10 20 30 0.5 0 0 0 0 0 0 0", "not a unit quaternion"},
      {"2 2 10 20 30 0.5 0 0 0 0 0 0 1", "kf_a 2 must be less than kf_b 2"},
      {"3 2 10 20 30 0.5 0 0 0 0 0 0 1", "kf_a 3 must be less than kf_b 2"},
      {"1 2 20 10 30 0.5 0 0 0 0 0 0 1", "frame_a 20 must be less than frame_b 10"},
      {"-1 2 10 20 30 0.5 0 0 0 0 0 0 1", "negative keyframe id"},
      {"1 2 -10 20 30 0.5 0 0 0 0 0 0 1", "negative frame index"},
      {"1 2 10 20 0 0.5 0 0 0 0 0 0 1", "inliers must be at least 1"},
      {"1 2 10 20 30 0 0 0 0 0 0 0 1", "ratio must be in (0, 1]"},
      {"1 2 10 20 30 -0.5 0 0 0 0 0 0 1", "ratio must be in (0, 1]"},
      {"1 2 10 20 30 1.0000001 0 0 0 0 0 0 1", "ratio must be in (0, 1]"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.line);
    // The bad line is line 5: the header, a good line and a comment come first.
    const std::string path = WriteWithHeader(dir, good + "# note\n" + c.line + "\n" + good);
    const std::string message = InputErrorOf([&] { ReadLoopFile(path); });
    EXPECT_NE(message.find(path + ":5:"), std::string::npos) << message;
    EXPECT_NE(message.find(c.message), std::string::npos) << message;
  }
}

TEST(LoopFile, AFileWithoutTheHeaderIsNotALoopsFile) {
  test::TempDir dir;
  const std::string path = dir / "poses.txt";
  test::WriteTextFile(path, "1 2 10 20 30 0.5 0 0 0 0 0 0 1\n");
  std::string message = InputErrorOf([&] { ReadLoopFile(path); });
  EXPECT_NE(message.find(path + ":1: not a loops file"), std::string::npos) << message;
  test::WriteTextFile(path, "# stereovo loops v2\n");
  EXPECT_NE(InputErrorOf([&] { ReadLoopFile(path); }).find("not a loops file"), std::string::npos);
  test::WriteTextFile(path, "");
  message = InputErrorOf([&] { ReadLoopFile(path); });
  EXPECT_NE(message.find(path + ": not a loops file"), std::string::npos) << message;
  message = InputErrorOf([&] { ReadLoopFile(dir / "missing.txt"); });
  EXPECT_NE(message.find("missing.txt"), std::string::npos) << message;
}

TEST(LoopFile, WritingAnEntryTheReaderWouldRejectIsABug) {
  const LoopFileEntry good = SampleLoops().front();
  EXPECT_NO_THROW(FormatLoopFile({good}));
  LoopFileEntry e = good;
  e.keyframe_b = e.keyframe_a;
  EXPECT_THROW(FormatLoopFile({good, e}), std::invalid_argument);
  e = good;
  e.frame_a = -1;
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
  e = good;
  e.inlier_ratio = 0.0;
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
  e = good;
  e.inliers = 0;
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
  e = good;
  e.T_a_b.translation().y() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
  e = good;
  e.T_a_b.linear() *= 1.01;  // not a rotation
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
  e = good;
  e.T_a_b.linear().col(0) *= -1.0;  // a reflection
  EXPECT_THROW(FormatLoopFile({e}), std::invalid_argument);
}

TEST(LoopFile, AnUnwritablePathIsAnInputError) {
  test::TempDir dir;
  const std::string path = dir / "no/such/folder/loops.txt";
  const std::string message = InputErrorOf([&] { WriteLoopFile(path, SampleLoops()); });
  EXPECT_NE(message.find(path), std::string::npos) << message;
}

}  // namespace
}  // namespace stereovo
