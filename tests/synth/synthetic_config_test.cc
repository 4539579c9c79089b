#include "synth/synthetic_config.h"

#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "synthetic_config_error.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::string SynthYaml() { return test::SourceDir() + "/configs/synth.yaml"; }

std::map<std::string, std::string> ValuesOf(const SyntheticSequenceOptions& options) {
  std::map<std::string, std::string> values;
  for (const auto& [key, value] : SyntheticConfigValues(options)) {
    EXPECT_TRUE(values.emplace(key, value).second) << "bound twice: " << key;
  }
  return values;
}

SyntheticSequenceOptions Defaults(SyntheticFormat format) {
  SyntheticSequenceOptions options;
  options.format = format;
  return options;
}

TEST(SyntheticConfig, DocumentedConfigListsEveryKeyWithItsDefault) {
  const std::map<std::string, std::string> bound = ValuesOf(SyntheticSequenceOptions());
  EXPECT_EQ(bound.size(), SyntheticConfigValues(SyntheticSequenceOptions()).size());
  EXPECT_EQ(test::YamlKeyValues(SynthYaml()), bound);
}

TEST(SyntheticConfig, DocumentedConfigLoadsToTheDefaults) {
  for (const SyntheticFormat format : {SyntheticFormat::kKitti, SyntheticFormat::kEuroc}) {
    const SyntheticSequenceOptions defaults = Defaults(format);
    EXPECT_EQ(ValuesOf(LoadSyntheticOptions(SynthYaml(), defaults)), ValuesOf(defaults))
        << ToName(format);
  }
}

TEST(SyntheticConfig, EveryKeyIsRead) {
  // Each key set to a value other than its default changes that key's value and no other, but
  // for the camera defaults that follow it; or it is an error naming the key (out of range, or
  // not of the format).
  const std::map<std::string, std::string> derived = {
      {"synth.width", "synth.cx"}, {"synth.height", "synth.cy"}, {"synth.fx", "synth.fy"}};
  const std::map<std::string, std::string> other = {
      {"synth.scene", "highway"}, {"synth.name", "x"}, {"synth.trajectory", "poses.txt"}};
  test::TempDir dir;
  for (const SyntheticFormat format : {SyntheticFormat::kKitti, SyntheticFormat::kEuroc}) {
    const SyntheticSequenceOptions defaults = Defaults(format);
    const std::map<std::string, std::string> values = ValuesOf(defaults);
    int loaded_count = 0;
    for (const auto& [key, value] : values) {
      std::string changed = other.count(key) ? other.at(key) : "";
      if (changed.empty()) {
        if (value == "true" || value == "false") {
          changed = value == "true" ? "false" : "true";
        } else {
          changed = std::to_string(std::stod(value) + 1.0);  // may be out of range: an error
        }
      }
      test::WriteTextFile(dir / "c.yaml",
                          "%YAML:1.0\nsynth:\n  " + key.substr(6) + ": " + changed + "\n");
      try {
        const std::map<std::string, std::string> loaded =
            ValuesOf(LoadSyntheticOptions(dir / "c.yaml", defaults));
        ++loaded_count;
        for (const auto& [k, v] : loaded) {
          if (k == key || (derived.count(key) && derived.at(key) == k)) {
            EXPECT_NE(v, values.at(k)) << "setting " << key << " left " << k;
          } else {
            EXPECT_EQ(v, values.at(k)) << "setting " << key << " changed " << k;
          }
        }
      } catch (const InputError& e) {
        EXPECT_NE(std::string(e.what()).find("config key '" + key + "'"), std::string::npos)
            << e.what();
      }
    }
    EXPECT_GT(loaded_count, 10) << ToName(format);
  }
}

TEST(SyntheticConfig, CameraDefaultsFollowTheKeysBeforeThem) {
  test::TempDir dir;
  auto load = [&](const std::string& yaml) {
    test::WriteTextFile(dir / "c.yaml", "%YAML:1.0\nsynth:\n" + yaml);
    return LoadSyntheticOptions(dir / "c.yaml").camera;
  };
  const StereoCamera half = load("  width: 620\n  height: 188\n  fx: 359\n");
  EXPECT_EQ(half.cx, 310.0);
  EXPECT_EQ(half.cy, 94.0);
  EXPECT_EQ(half.fy, 359.0);
  const StereoCamera given = load("  width: 620\n  cx: 300.5\n  fx: 359\n  fy: 360\n");
  EXPECT_EQ(given.cx, 300.5);
  EXPECT_EQ(given.cy, SyntheticSequenceOptions::DefaultCamera().cy);
  EXPECT_EQ(given.fy, 360.0);
  EXPECT_EQ(load("  width: 1241\n").cx, SyntheticSequenceOptions::DefaultCamera().cx);
}

TEST(SyntheticConfig, ErrorsNameTheKeyAsTheyAlwaysHave) {
  using test::SyntheticConfigError;
  EXPECT_EQ(SyntheticConfigError("  seed: -1\n"), "config key 'synth.seed': must be >= 0, got -1");
  EXPECT_EQ(SyntheticConfigError("  max_speed: 4\n"),
            "config key 'synth.max_speed': must be >= synth.min_speed");
  EXPECT_EQ(SyntheticConfigError("  width: 8\n"),
            "config key 'synth.width': image size must be within [16, 16384], got 8x376");
  EXPECT_EQ(SyntheticConfigError("  height: 8\n"),
            "config key 'synth.width': image size must be within [16, 16384], got 1241x8");
  EXPECT_EQ(SyntheticConfigError("  right_cx_offset: 1\n", SyntheticFormat::kEuroc),
            "config key 'synth.right_cx_offset': calibration errors are rendered for --format "
            "kitti only (the euroc format takes synth.right_time_offset_ms)");
  EXPECT_EQ(SyntheticConfigError("  slope: 0.1\n", SyntheticFormat::kEuroc),
            "config key 'synth.slope': the street drive does not apply to the euroc format (it "
            "flies synth.flight_speed through a courtyard, or replays --trajectory)");
  EXPECT_EQ(SyntheticConfigError("  scene: highway\n  margin: 10\n"),
            "config key 'synth.margin': applies to --scene street only (the highway has "
            "synth.lanes and synth.traffic_per_km)");
  EXPECT_EQ(SyntheticConfigError("  building_probability: 2\n"),
            "config key 'synth.building_probability': must be within [0, 1], got 2.000000");
}

TEST(SyntheticConfig, ValidationNamesTheKeyOfOptionsSetInCode) {
  SyntheticSequenceOptions options;
  EXPECT_EQ(test::SyntheticOptionsError(options), "");
  options.right_error.cx_offset_px = 60.0;
  EXPECT_EQ(test::SyntheticOptionsError(options),
            "config key 'synth.right_cx_offset': must be within [-50, 50] px, got 60");
  options = SyntheticSequenceOptions();
  options.euroc.clearance = 0.0;  // bound to no key: the message says what it is
  EXPECT_EQ(test::SyntheticOptionsError(options),
            "the courtyard's clearance must be within [0.2, 10) m");
  EXPECT_EQ(SyntheticKey(options, &options.scene), "synth.scene");
  EXPECT_EQ(SyntheticKey(options, &options.euroc.courtyard.depth), "synth.courtyard_depth");
  EXPECT_EQ(SyntheticKey(options, &options.euroc.clearance), "");
  EXPECT_EQ(SyntheticKey(options, nullptr), "");
}

}  // namespace
}  // namespace stereovo
