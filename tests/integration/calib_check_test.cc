// `stereovo calib-check` end to end: on a short synthetic drive whose right camera is rendered
// 1.3 px off its stated cx (then again with calib.txt corrected), and on the shared resting
// EuRoC clip, where the JSON must say honestly that the offset could not be observed.
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/io/trajectory_io.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::string EurocClipDir() { return test::SharedDataDir() + "/euroc/V1_01_micro"; }

bool Contains(const std::string& text, const std::string& needle) {
  return text.find(needle) != std::string::npos;
}

// Runs calib-check with --json; returns the document, and the command's output in *out.
nlohmann::ordered_json CalibCheck(const std::string& args, const std::string& json_path,
                                  std::string* out) {
  const int status = test::RunShell(
      test::StereovoBinary() + " calib-check --quiet " + args + " --json " + json_path, out);
  EXPECT_EQ(status, 0) << *out;
  return test::ReadJsonFile(json_path);
}

// The keys every report has, with their types; the disparity offset is a number exactly when
// it was estimated, and a verdict that did not observe it says so.
void ExpectReportShape(const nlohmann::ordered_json& j) {
  for (const char* key : {"disparity_offset_px", "disparity_offset_sigma_px",
                          "row_offset_median_px", "row_offset_mad_px", "frames_used", "verdict",
                          "disparity_offset_observable", "row_offset_slope_u_per_100px",
                          "row_offset_slope_v_per_100px", "row_offset_samples", "calibration"}) {
    ASSERT_TRUE(j.contains(key)) << key << " missing in\n" << j.dump(2);
  }
  EXPECT_TRUE(j["frames_used"].is_number_integer());
  EXPECT_TRUE(j["verdict"].is_string());
  EXPECT_FALSE(j["verdict"].get<std::string>().empty());
  EXPECT_TRUE(j["disparity_offset_observable"].is_boolean());
  for (const char* key : {"row_offset_median_px", "row_offset_mad_px",
                          "row_offset_slope_u_per_100px", "row_offset_slope_v_per_100px"}) {
    ASSERT_TRUE(j[key].is_number()) << key << ": " << j[key].dump();
    EXPECT_TRUE(std::isfinite(j[key].get<double>())) << key;
  }
  for (const char* key : {"fx_px", "cx_px", "cy_px", "baseline_m"}) {
    EXPECT_TRUE(j["calibration"][key].is_number()) << key;
  }
  const bool estimated = j["disparity_offset_estimated"].get<bool>();
  EXPECT_EQ(j["disparity_offset_px"].is_number(), estimated) << j.dump(2);
  EXPECT_EQ(j["disparity_offset_sigma_px"].is_number(), estimated) << j.dump(2);
  const std::string verdict = j["verdict"];
  if (!j["disparity_offset_observable"].get<bool>()) {
    EXPECT_TRUE(Contains(verdict, "disparity offset not estimated") ||
                Contains(verdict, "disparity offset not observable") ||
                Contains(verdict, "disparity offset poorly observed"))
        << verdict;
    EXPECT_NE(verdict, "consistent");
  }
}

TEST(CalibCheck, SyntheticDriveFindsTheRightCxOffsetAndAlignedRows) {
  test::TempDir dir;
  std::string out;
  ASSERT_EQ(test::RunShell(test::StereovoBinary() + " synth --output " + dir / "synth" +
                               " --frames 48 --seed 3 --right-cx-offset 1.3",
                           &out),
            0)
      << out;
  const std::string sequence = dir / "synth/sequences/00";
  const nlohmann::ordered_json j =
      CalibCheck("--sequence " + sequence + " --output " + dir / "traj.txt" + " --write-config " +
                     dir / "rig.yaml",
                 dir / "check.json", &out);
  ExpectReportShape(j);
  EXPECT_EQ(j["frames_used"], 48);
  EXPECT_EQ(j["layout"], "kitti");
  EXPECT_EQ(ReadKittiPoses(dir / "traj.txt").size(), 48u);
  // Rendered through one exact pinhole pair: the rows agree to a small fraction of a pixel, with
  // offsets measured on every frame.
  EXPECT_EQ(j["row_offset_frames"], 48);
  EXPECT_GT(j["row_offset_samples"].get<int>(), 1000);
  EXPECT_LT(std::abs(j["row_offset_median_px"].get<double>()), 0.05);
  EXPECT_LT(j["row_offset_mad_px"].get<double>(), 0.2);
  EXPECT_LT(std::abs(j["row_offset_slope_u_per_100px"].get<double>()), 0.05);
  EXPECT_LT(std::abs(j["row_offset_slope_v_per_100px"].get<double>()), 0.05);
  EXPECT_EQ(j["row_offset_check"], "consistent");
  // A drive: the camera moves far enough for the offset to be observable, and measured
  // disparities are 1.3 px too small (48 frames leave some of the start-up in the estimate).
  EXPECT_GT(j["displacement_baselines"].get<double>(), 4.0);
  ASSERT_TRUE(j["disparity_offset_px"].is_number()) << j.dump(2);
  EXPECT_NEAR(j["disparity_offset_px"].get<double>(), -1.3, 0.35);
  EXPECT_LT(j["disparity_offset_sigma_px"].get<double>(), 0.5);
  EXPECT_TRUE(Contains(j["verdict"], "P1[0][2]")) << j["verdict"];
  // On the rendered world the constant offset holds over the whole image: its halves agree.
  ASSERT_TRUE(j["disparity_offset_upper_half_px"].is_number()) << j.dump(2);
  ASSERT_TRUE(j["disparity_offset_lower_half_px"].is_number()) << j.dump(2);
  EXPECT_LT(j["disparity_offset_systematic_px"].get<double>(), 0.15);
  EXPECT_GE(j["disparity_offset_total_sigma_px"].get<double>(),
            j["disparity_offset_sigma_px"].get<double>());
  EXPECT_FALSE(Contains(j["verdict"], "not one number")) << j["verdict"];
  // Its profile over 8 bands of rows and of columns is flat to a few tenths of a pixel around
  // the offset, and names the bands' pixels.
  for (const char* key : {"disparity_offset_row_profile", "disparity_offset_column_profile"}) {
    const nlohmann::ordered_json& profile = j[key];
    ASSERT_TRUE(profile.is_array()) << key;
    ASSERT_EQ(profile.size(), 8u) << key;
    EXPECT_EQ(profile[0]["begin_px"], 0) << key;
    EXPECT_EQ(profile[7]["end_px"], std::string(key).find("row") != std::string::npos ? 376 : 1241);
    int read = 0;
    for (const auto& band : profile) {
      if (!band["px"].is_number()) continue;
      ++read;
      EXPECT_NEAR(band["px"].get<double>(), j["disparity_offset_px"].get<double>(), 0.4)
          << key << " " << band.dump();
    }
    EXPECT_GE(read, 6) << key;
  }
  EXPECT_TRUE(Contains(out, "  down the image (each band its own offset")) << out;
  // The disparity field is estimated beside the offset; the rendered images have none.
  for (const char* key : {"disparity_field_rows_px", "disparity_field_columns_px"}) {
    ASSERT_TRUE(j[key].is_number()) << key;
    std::printf("%s %+.3f\n", key, j[key].get<double>());
    EXPECT_NEAR(j[key].get<double>(), 0.0, 0.3) << key;
    EXPECT_GT(
        j[std::string(key).replace(std::string(key).size() - 3, 3, "_sigma_px")].get<double>(),
        0.0);
  }
  EXPECT_TRUE(Contains(out, "disparity field: ")) << out;
  // The human report ends with the same verdict.
  EXPECT_TRUE(Contains(out, "verdict: " + j["verdict"].get<std::string>() + "\n")) << out;
  std::printf("synthetic verdict: %s\n", j["verdict"].get<std::string>().c_str());

  // --write-config: every key, the defaults' values but for the offset it found off; the field,
  // consistent, is 0. pnp, which has no window to estimate the offset in, run with it lands
  // within a small fraction of its error without (rendered: 0.365 m -> 0.014 m ATE).
  const std::map<std::string, std::string> written = test::YamlKeyValues(dir / "rig.yaml");
  std::map<std::string, std::string> defaults =
      test::YamlKeyValues(test::SourceDir() + "/configs/kitti.yaml");
  ASSERT_EQ(written.size(), defaults.size());
  // The same value: the same number ("2.0", "2") or the same word (kitti.yaml's comments cut).
  const auto same = [](const std::string& a, std::string b) {
    b = b.substr(0, b.find('#'));
    while (!b.empty() && b.back() == ' ') b.pop_back();
    char* end_a = nullptr;
    char* end_b = nullptr;
    const double x = std::strtod(a.c_str(), &end_a), y = std::strtod(b.c_str(), &end_b);
    return *end_a == '\0' && *end_b == '\0' && !a.empty() && !b.empty() ? x == y : a == b;
  };
  for (const auto& [key, value] : written) {
    ASSERT_TRUE(defaults.count(key)) << key;
    if (key == "backend.disparity_offset_px") {
      EXPECT_NEAR(std::stod(value), j["disparity_offset_px"].get<double>(), 1e-12);
    } else {
      EXPECT_TRUE(same(value, defaults[key])) << key << ": " << value << " vs " << defaults[key];
    }
  }
  EXPECT_EQ(j["disparity_field_check"], "consistent");
  const auto pnp_ate = [&](const std::string& config) {
    std::string log;
    EXPECT_EQ(test::RunShell(test::StereovoBinary() + " run --quiet --mode pnp --sequence " +
                                 sequence + config + " --output " + dir / "pnp.txt",
                             &log),
              0)
        << log;
    EXPECT_EQ(test::RunShell(test::StereovoBinary() + " eval --gt " + dir / "synth/poses/00.txt" +
                                 " --est " + dir / "pnp.txt" + " --json " + dir / "pnp.json",
                             &log),
              0)
        << log;
    return test::ReadJsonFile(dir / "pnp.json")["ate_rmse_m"].get<double>();
  };
  const double uncorrected = pnp_ate(""), corrected = pnp_ate(" --config " + dir / "rig.yaml");
  std::printf("pnp ATE %.4f m, with the written config %.4f m\n", uncorrected, corrected);
  EXPECT_LT(corrected, 0.2 * uncorrected);

  // The correction the verdict asks for, made in calib.txt (P1[0][2] + 1.3), takes effect: the
  // odometry reads the right principal point and finds the rest consistent.
  std::ifstream in(sequence + "/calib.txt");
  std::string line, text;
  while (std::getline(in, line)) {
    if (line.rfind("P1:", 0) == 0) {
      std::istringstream numbers(line.substr(3));
      std::vector<double> p1((std::istream_iterator<double>(numbers)),
                             std::istream_iterator<double>());
      ASSERT_EQ(p1.size(), 12u) << line;
      p1[2] += 1.3;
      std::ostringstream fixed;
      fixed.precision(12);
      fixed << "P1:";
      for (const double x : p1) fixed << ' ' << x;
      line = fixed.str();
    }
    text += line + "\n";
  }
  in.close();
  test::WriteTextFile(sequence + "/calib.txt", text);
  const nlohmann::ordered_json fixed = CalibCheck(
      "--sequence " + sequence + " --output " + dir / "traj2.txt", dir / "check2.json", &out);
  EXPECT_NEAR(fixed["calibration"]["right_cx_offset_px"].get<double>(), 1.3, 1e-9);
  ASSERT_TRUE(fixed["disparity_offset_px"].is_number()) << fixed.dump(2);
  EXPECT_NEAR(fixed["disparity_offset_px"].get<double>(), 0.0, 0.35);
  EXPECT_FALSE(Contains(fixed["verdict"], "P1[0][2]")) << fixed["verdict"];
  std::printf("after the correction: %s\n", fixed["verdict"].get<std::string>().c_str());
}

TEST(CalibCheck, RestingEurocClipCannotObserveTheOffset) {
  STEREOVO_REQUIRE_SHARED_DATA(EurocClipDir());
  test::TempDir dir;
  std::string out;
  const nlohmann::ordered_json j =
      CalibCheck("--sequence " + EurocClipDir(), dir / "check.json", &out);
  ExpectReportShape(j);
  EXPECT_EQ(j["layout"], "euroc");
  EXPECT_EQ(j["frames_used"], 60);
  EXPECT_TRUE(j["calibration"]["rectified_on_load"].get<bool>());
  // The drone rests: whatever the backend can estimate, this clip cannot show the offset.
  EXPECT_FALSE(j["disparity_offset_observable"].get<bool>());
  EXPECT_LT(j["displacement_baselines"].get<double>(), 1.0);
  const std::string verdict = j["verdict"];
  EXPECT_EQ(verdict.rfind("disparity offset not observable: too little motion", 0), 0u) << verdict;
  // EuRoC's calibration rectifies the rows to a tenth of a pixel.
  EXPECT_LE(std::abs(j["row_offset_median_px"].get<double>()), 0.1);
  EXPECT_EQ(j["row_offset_check"], "consistent");
  EXPECT_TRUE(Contains(verdict, "rows consistent")) << verdict;
}

}  // namespace
}  // namespace stereovo
