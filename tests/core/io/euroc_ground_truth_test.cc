#include "core/io/euroc_ground_truth.h"

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

namespace fs = std::filesystem;

const char kHeader[] =
    "#timestamp, p_RS_R_x [m], p_RS_R_y [m], p_RS_R_z [m], q_RS_w [], q_RS_x [], q_RS_y [], "
    "q_RS_z [], v_RS_R_x [m s^-1], v_RS_R_y [m s^-1], v_RS_R_z [m s^-1], b_w_RS_S_x [rad s^-1], "
    "b_w_RS_S_y [rad s^-1], b_w_RS_S_z [rad s^-1], b_a_RS_S_x [m s^-2], b_a_RS_S_y [m s^-2], "
    "b_a_RS_S_z [m s^-2]\n";

class EurocGroundTruthTest : public ::testing::Test {
 protected:
  std::string Write(const std::string& name, const std::string& rows) {
    const std::string path = dir_ / name;
    fs::create_directories(fs::path(path).parent_path());
    std::ofstream(path) << kHeader << rows;
    return path;
  }

  // The message of the InputError reading `path` throws.
  static std::string ErrorOf(const std::string& path) {
    try {
      ReadEurocGroundTruth(path);
    } catch (const InputError& e) {
      return e.what();
    }
    return "";
  }

  test::TempDir dir_;
};

TEST_F(EurocGroundTruthTest, ReadsPositionsQuaternionsWFirstAndExactTimes) {
  // Rows as in V1_01_easy: all 17 columns; then one with the 8 pose columns and spaces.
  const std::string path =
      Write("data.csv",
            "1403715273262142976,0.878612,2.142470,0.947262,0.060514,-0.828459,-0.058956,-0.553641,"
            "0.009474,-0.014009,-0.002741,-0.002229,0.020700,0.076350,-0.012492,0.547666,0.069073\n"
            "1403715273267143168 , 1.5, 2.5, 3.5, 0.7071067811865476, 0, 0.7071067811865476, 0\n");
  const Trajectory t = ReadEurocGroundTruth(path);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t.timestamps_ns, (std::vector<int64_t>{1403715273262142976, 1403715273267143168}));
  EXPECT_DOUBLE_EQ(t.timestamps[0], 1403715273.262142976);
  EXPECT_EQ(t.poses[0].translation(), Eigen::Vector3d(0.878612, 2.142470, 0.947262));
  const Eigen::Quaterniond q0(0.060514, -0.828459, -0.058956, -0.553641);  // w, x, y, z
  EXPECT_TRUE(t.poses[0].linear().isApprox(q0.normalized().toRotationMatrix(), 1e-12));
  // 90 degrees about y: x goes to -z.
  EXPECT_TRUE(
      (t.poses[1].linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d(0, 0, -1), 1e-12));
  EXPECT_EQ(t.poses[1].translation(), Eigen::Vector3d(1.5, 2.5, 3.5));
}

TEST_F(EurocGroundTruthTest, MalformedRowsNameFileAndLine) {
  EXPECT_NE(ErrorOf(Write("a.csv", "1,0,0,0,1,0,0,0\n2,0,0,0,1,0,0\n")).find("a.csv:3"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("b.csv", "1.5e9,0,0,0,1,0,0,0\n")).find("b.csv:2: timestamp"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("c.csv", "1,0,0,x,1,0,0,0\n")).find("c.csv:2: field 4"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("d.csv", "1,0,0,0,0,0,0,0\n")).find("d.csv:2: zero quaternion"),
            std::string::npos);
  EXPECT_NE(ErrorOf(Write("e.csv", "")).find("e.csv: no poses"), std::string::npos);
  EXPECT_NE(ErrorOf(Write("f.csv", "1,0,0,0,1,0,0,0,0,0,0,0,0,0,0,0,nan\n")).find("f.csv:2"),
            std::string::npos);
  EXPECT_NE(ErrorOf(dir_ / "missing.csv").find("missing.csv"), std::string::npos);
}

TEST_F(EurocGroundTruthTest, FolderResolvesToTheGroundTruthCsv) {
  const std::string in_mav0 =
      Write("V1/mav0/state_groundtruth_estimate0/data.csv", "1,0,0,0,1,0,0,0\n");
  EXPECT_EQ(ResolveGroundTruthPath(dir_ / "V1"), in_mav0);
  const std::string direct = Write("V2/state_groundtruth_estimate0/data.csv", "1,0,0,0,1,0,0,0\n");
  EXPECT_EQ(ResolveGroundTruthPath(dir_ / "V2"), direct);
  EXPECT_EQ(ResolveGroundTruthPath(in_mav0), in_mav0);                    // a file: itself
  EXPECT_EQ(ResolveGroundTruthPath(dir_ / "nothing"), dir_ / "nothing");  // reading names it
  fs::create_directories(dir_ / "empty");
  try {
    ResolveGroundTruthPath(dir_ / "empty");
    FAIL() << "no error for a folder without ground truth";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("empty: folder holds no ground truth"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace stereovo
