#include "core/io/trajectory_io.h"

#include <cstdint>
#include <fstream>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

Pose Moved(double x) {
  Pose T = Pose::Identity();
  T.translation().x() = x;
  return T;
}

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

TEST(TrajectoryIo, KittiAndTumTextWithoutExactTimesAreAsBefore) {
  Trajectory traj;
  traj.poses = {Pose::Identity(), Moved(1.5)};
  EXPECT_EQ(FormatKittiPoses({Moved(1.5)}),
            "1.000000000e+00 0.000000000e+00 0.000000000e+00 1.500000000e+00 0.000000000e+00 "
            "1.000000000e+00 0.000000000e+00 0.000000000e+00 0.000000000e+00 0.000000000e+00 "
            "1.000000000e+00 0.000000000e+00\n");
  const std::string header = "# timestamp tx ty tz qx qy qz qw\n";
  // No times: 0.1 s steps.
  EXPECT_EQ(FormatTumTrajectory(traj),
            header +
                "0.000000 0.000000000 0.000000000 0.000000000 0.000000000 0.000000000 "
                "0.000000000 1.000000000\n"
                "0.100000 1.500000000 0.000000000 0.000000000 0.000000000 0.000000000 "
                "0.000000000 1.000000000\n");
  traj.timestamps = {1403715273.262142976, 1403715273.312143104};
  EXPECT_EQ(FormatTumTrajectory(traj).substr(header.size(), 18), "1403715273.262143 ");
}

TEST(TrajectoryIo, TumTextOfNanosecondTimesIsExact) {
  Trajectory traj;
  traj.poses = {Pose::Identity(), Moved(1.5), Moved(2.0)};
  traj.timestamps_ns = {1403715273262142976, 1403715273312143104, 5};
  traj.timestamps = {1.0, 2.0, 3.0};  // not used when the exact times are there
  const std::string text = FormatTumTrajectory(traj);
  EXPECT_NE(text.find("\n1403715273.262142976 0.000000000 "), std::string::npos) << text;
  EXPECT_NE(text.find("\n1403715273.312143104 1.500000000 "), std::string::npos) << text;
  EXPECT_NE(text.find("\n0.000000005 2.000000000 "), std::string::npos) << text;

  test::TempDir dir;
  WriteTumTrajectory(dir / "t.tum", traj);
  const Trajectory back = ReadTumTrajectory(dir / "t.tum");
  EXPECT_EQ(back.timestamps_ns, traj.timestamps_ns);
  ASSERT_EQ(back.timestamps.size(), 3u);
  EXPECT_EQ(back.timestamps[0], 1403715273.262142976);  // the double nearest to the text
  EXPECT_EQ(back.poses[1].translation().x(), 1.5);
  EXPECT_EQ(TimestampsInNs(back), traj.timestamps_ns);

  traj.timestamps_ns.pop_back();
  EXPECT_THROW(FormatTumTrajectory(traj), std::invalid_argument);
}

TEST(TrajectoryIo, FormatNsAsSecondsKeepsNineDecimalsAndTheSign) {
  EXPECT_EQ(FormatNsAsSeconds(0), "0.000000000");
  EXPECT_EQ(FormatNsAsSeconds(1500000000), "1.500000000");
  EXPECT_EQ(FormatNsAsSeconds(-1), "-0.000000001");
  EXPECT_EQ(FormatNsAsSeconds(-2500000000), "-2.500000000");
  EXPECT_EQ(FormatNsAsSeconds(std::numeric_limits<int64_t>::max()), "9223372036.854775807");
  EXPECT_EQ(FormatNsAsSeconds(std::numeric_limits<int64_t>::min()), "-9223372036.854775808");
}

TEST(TrajectoryIo, TumTimesThatAreNotPlainDecimalsHaveNoExactCopy) {
  test::TempDir dir;
  test::WriteTextFile(dir / "sci.tum", "1.5e+00 0 0 0 0 0 0 1\n2.5e+00 1 0 0 0 0 0 1\n");
  Trajectory t = ReadTumTrajectory(dir / "sci.tum");
  EXPECT_EQ(t.timestamps, (std::vector<double>{1.5, 2.5}));
  EXPECT_TRUE(t.timestamps_ns.empty());
  EXPECT_EQ(TimestampsInNs(t), (std::vector<int64_t>{1500000000, 2500000000}));
  // One such line is enough: the exact times are all or nothing.
  test::WriteTextFile(dir / "mixed.tum", "1.5 0 0 0 0 0 0 1\n2.5e+00 1 0 0 0 0 0 1\n");
  t = ReadTumTrajectory(dir / "mixed.tum");
  EXPECT_EQ(t.timestamps.size(), 2u);
  EXPECT_TRUE(t.timestamps_ns.empty());
  test::WriteTextFile(dir / "plain.tum", "# comment\n1.5 0 0 0 0 0 0 1\n\n2.25 1 0 0 0 0 0 1\n");
  t = ReadTrajectory(dir / "plain.tum");
  EXPECT_EQ(t.timestamps_ns, (std::vector<int64_t>{1500000000, 2250000000}));
  // KITTI files have no times.
  WriteKittiPoses(dir / "k.txt", {Pose::Identity(), Moved(1.0)});
  t = ReadTrajectory(dir / "k.txt");
  EXPECT_FALSE(t.has_timestamps());
  EXPECT_TRUE(t.timestamps_ns.empty());
  test::WriteTextFile(dir / "zero.tum", "1.5 0 0 0 0 0 0 1\n2.5 1 0 0 0 0 0 0\n");
  EXPECT_NE(InputErrorOf([&] { ReadTumTrajectory(dir / "zero.tum"); }).find("zero.tum:2"),
            std::string::npos);
}

TEST(TrajectoryIo, ReadTrajectoryDetectsTheEurocCsv) {
  test::TempDir dir;
  test::WriteTextFile(dir / "gt.txt",
                      "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], "
                      "q_RS_y [], q_RS_z []\n"
                      "1403715273262142976,1,2,3,1,0,0,0\n1403715273267142912,1.5,2,3,1,0,0,0\n");
  const Trajectory t = ReadTrajectory(dir / "gt.txt");
  EXPECT_EQ(t.timestamps_ns, (std::vector<int64_t>{1403715273262142976, 1403715273267142912}));
  EXPECT_EQ(t.poses[1].translation(), Eigen::Vector3d(1.5, 2, 3));
}

TEST(TrajectoryIo, ReadTimesIntoFillsTheTimesOfAKittiTrajectory) {
  test::TempDir dir;
  Trajectory t;
  t.poses = {Pose::Identity(), Moved(1.0), Moved(2.0)};
  test::WriteTextFile(dir / "kitti_times.txt", "0.000000e+00\n1.036224e-01\n2.072448e-01\n");
  ReadTimesInto(dir / "kitti_times.txt", &t);
  EXPECT_EQ(t.timestamps, (std::vector<double>{0.0, 1.036224e-01, 2.072448e-01}));
  EXPECT_TRUE(t.timestamps_ns.empty());
  EXPECT_EQ(TimestampsInNs(t), (std::vector<int64_t>{0, 103622400, 207244800}));
  test::WriteTextFile(dir / "plain.txt", "0.0\n0.1\n\n0.2\n");
  ReadTimesInto(dir / "plain.txt", &t);
  EXPECT_EQ(t.timestamps_ns, (std::vector<int64_t>{0, 100000000, 200000000}));

  test::WriteTextFile(dir / "two.txt", "0.0\n0.1\n");
  EXPECT_NE(InputErrorOf([&] { ReadTimesInto(dir / "two.txt", &t); }).find("2 timestamps for 3"),
            std::string::npos);
  test::WriteTextFile(dir / "back.txt", "0.0\n0.2\n0.1\n");
  EXPECT_NE(InputErrorOf([&] { ReadTimesInto(dir / "back.txt", &t); }).find("back.txt:3"),
            std::string::npos);
  test::WriteTextFile(dir / "bad.txt", "0.0\nsoon\n0.2\n");
  EXPECT_NE(InputErrorOf([&] { ReadTimesInto(dir / "bad.txt", &t); }).find("bad.txt:2"),
            std::string::npos);
  EXPECT_EQ(t.timestamps_ns, (std::vector<int64_t>{0, 100000000, 200000000}));  // untouched
}

}  // namespace
}  // namespace stereovo
