#include "core/io/kitti_oxts.h"

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

std::string DayDir() { return test::SharedDataDir() + "/kitti-raw/2011_09_26"; }

const std::vector<OxtsPacket> kPackets = {{49.0, 8.4, 110.0, 0.0, 0.0, 0.0},
                                          {49.00001, 8.40002, 110.5, 0.01, -0.02, 0.5},
                                          {49.00003, 8.40001, 111.0, -0.01, 0.03, 1.2}};

void ExpectPose(const Pose& T, const double (&expected)[3][4]) {
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 4; ++c) EXPECT_NEAR(T.matrix()(r, c), expected[r][c], 1e-6) << r << c;
  }
}

// Poses computed by hand (the devkit's formulas evaluated independently, in Python's math): the
// IMU of packets 1 and 2 in packet 0's frame.
TEST(OxtsToImuPoses, MatchesTheDevkitsConversion) {
  const std::vector<Pose> poses = OxtsToImuPoses(kPackets);
  ASSERT_EQ(poses.size(), 3u);
  EXPECT_TRUE(poses[0].matrix().isIdentity(1e-12));
  const double p1[3][4] = {{0.877407051, -0.479577069, -0.012755428, 1.460643141},
                           {0.479329657, 0.877442806, -0.018363072, 1.113195021},
                           {0.019998667, 0.009997833, 0.999750017, 0.5}};
  const double p2[3][4] = {{0.362194706, -0.932101174, 0.001548323, 0.73032157},
                           {0.9316197, 0.362060072, 0.031579098, 3.339585731},
                           {-0.0299955, -0.009995334, 0.999500057, 1.0}};
  ExpectPose(poses[1], p1);
  ExpectPose(poses[2], p2);
}

// A drive folder with those packets beside the shared day's calibration: camera 00 poses
// T_cam_imu T_imu T_cam_imu^-1, with the packets' times.
TEST(KittiOxtsGroundTruth, CameraPosesAndTimes) {
  STEREOVO_REQUIRE_SHARED_DATA(DayDir() + "/calib_imu_to_velo.txt");
  test::TempDir dir;
  const fs::path day = fs::path(dir / "2011_09_26");
  const fs::path oxts = day / "2011_09_26_drive_0099_sync" / "oxts";
  fs::create_directories(oxts / "data");
  for (const char* f : {"calib_cam_to_cam.txt", "calib_imu_to_velo.txt", "calib_velo_to_cam.txt"}) {
    fs::create_symlink(DayDir() + "/" + f, day / f);
  }
  std::string times;
  for (size_t i = 0; i < kPackets.size(); ++i) {
    const OxtsPacket& p = kPackets[i];
    char name[32], line[512];
    std::snprintf(name, sizeof(name), "%010zu.txt", i);
    std::snprintf(line, sizeof(line),
                  "%.9f %.9f %.9f %.9f %.9f %.9f 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16 17 0.1 "
                  "0.2 4 8 5 5 5\n",
                  p.lat_deg, p.lon_deg, p.alt_m, p.roll, p.pitch, p.yaw);
    test::WriteTextFile((oxts / "data" / name).string(), line);
    times += "2011-09-26 13:02:25." + std::to_string(100 + 100 * i) + "000000\n";
  }
  test::WriteTextFile((oxts / "timestamps.txt").string(), times);
  EXPECT_TRUE(IsKittiOxtsFolder(oxts.string()));
  EXPECT_TRUE(IsKittiOxtsFolder(oxts.parent_path().string()));  // the drive holding it
  const Trajectory gt = ReadKittiOxtsGroundTruth(oxts.parent_path().string());
  ASSERT_EQ(gt.size(), 3u);
  ASSERT_EQ(gt.timestamps_ns.size(), 3u);
  EXPECT_EQ(gt.timestamps_ns[1], 1317042145200000000LL);
  EXPECT_TRUE(gt.has_timestamps());
  const double c1[3][4] = {{0.877480849, -0.022902132, -0.479064368, -1.653340088},
                           {0.013490743, 0.999642683, -0.02307847, -0.513055853},
                           {0.47942171, 0.013787981, 0.877476261, 1.47316554}};
  const double c2[3][4] = {{0.361980029, 0.021022654, -0.931948682, -4.565046344},
                           {-0.004838957, 0.999774632, 0.020673147, -0.986847398},
                           {0.932173204, -0.002973609, 0.362000171, 0.342241551}};
  ExpectPose(gt.poses[1], c1);
  ExpectPose(gt.poses[2], c2);

  // Bad input names the file.
  test::WriteTextFile((oxts / "data" / "0000000001.txt").string(), "49.0 8.4 110\n");
  try {
    ReadKittiOxtsGroundTruth(oxts.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("0000000001.txt: an OXTS packet has 30 numbers, found 3"),
              std::string::npos)
        << e.what();
  }
  test::WriteTextFile((oxts / "timestamps.txt").string(), "2011-09-26 13:02:25.1\n");
  try {
    ReadKittiOxtsGroundTruth(oxts.string());
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("has 1 timestamps for 3 packets"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stereovo
