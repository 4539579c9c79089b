#include "backend/odometry_config.h"

#include <fstream>
#include <limits>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

std::string KittiYaml() { return test::SourceDir() + "/configs/kitti.yaml"; }

// The dotted keys that a YAML file of nested maps sets ("backend.batch.loss").
std::set<std::string> KeysOfYaml(const std::string& path) {
  std::set<std::string> keys;
  for (const auto& [key, value] : test::YamlKeyValues(path)) keys.insert(key);
  return keys;
}

std::map<std::string, std::string> ValuesOf(const OdometryOptions& options) {
  std::map<std::string, std::string> values;
  for (const auto& [key, value] : OdometryConfigValues(options)) values[key] = value;
  return values;
}

// A configuration file setting the one dotted key to `value`.
std::string WriteKey(const test::TempDir& dir, const std::string& key, const std::string& value) {
  std::string yaml;
  std::string indent;
  std::stringstream parts(key);
  std::string part;
  std::vector<std::string> names;
  while (std::getline(parts, part, '.')) names.push_back(part);
  for (size_t i = 0; i + 1 < names.size(); ++i) {
    yaml += indent + names[i] + ":\n";
    indent += "  ";
  }
  yaml += indent + names.back() + ": " + value + "\n";
  const std::string path = dir / "c.yaml";
  std::ofstream(path) << yaml;
  return path;
}

std::string LoadError(const std::string& path) {
  try {
    LoadOdometryOptions(path);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(OdometryConfig, DocumentedConfigIsTheDefault) {
  EXPECT_EQ(ValuesOf(LoadOdometryOptions(KittiYaml())), ValuesOf(OdometryOptions()));
  EXPECT_EQ(ValuesOf(LoadOdometryOptions("")), ValuesOf(OdometryOptions()));
}

TEST(OdometryConfig, EveryKeyIsDocumentedInKittiYaml) {
  std::set<std::string> bound;
  for (const auto& [key, value] : OdometryConfigValues(OdometryOptions())) {
    EXPECT_TRUE(bound.insert(key).second) << "bound twice: " << key;
  }
  EXPECT_EQ(bound, KeysOfYaml(KittiYaml()));
}

TEST(OdometryConfig, EveryKeyIsRead) {
  // Each key set to a value other than its default changes exactly that key's value.
  const std::map<std::string, std::string> defaults = ValuesOf(OdometryOptions());
  const std::map<std::string, std::string> other = {
      {"odometry.mode", "pnp"},
      {"features.type", "orb"},
      {"features.pyramid", "direct"},
      {"stereo.method", "bm"},
      {"association.consistency", "clique"},
      {"stereo.subpixel_method", "parabola"},
      {"motion.estimator", "alignment"},
      {"backend.loss", "cauchy"},
      {"backend.batch.loss", "none"},
      {"backend.stereo_residual", "right_column"},
      {"backend.batch.stereo_residual", "right_column"}};
  test::TempDir dir;
  for (const auto& [key, value] : defaults) {
    std::string changed = other.count(key) ? other.at(key) : "";
    if (changed.empty()) {
      if (value == "true" || value == "false") {
        changed = value == "true" ? "false" : "true";
      } else {
        changed = std::to_string(std::stod(value) + 1.0);  // may be out of range: then an error
      }
    }
    const std::string path = WriteKey(dir, key, changed);
    try {
      const std::map<std::string, std::string> loaded = ValuesOf(LoadOdometryOptions(path));
      for (const auto& [k, v] : loaded) {
        if (k == key) {
          EXPECT_NE(v, value) << key;
        } else {
          EXPECT_EQ(v, defaults.at(k)) << "setting " << key << " changed " << k;
        }
      }
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(key), std::string::npos) << e.what();
    }
  }
}

TEST(OdometryConfig, ChoicesAcceptTheirWordsAndListThemOtherwise) {
  const std::map<std::string, std::vector<std::string>> choices = {
      {"odometry.mode", {"pnp", "ba"}},
      {"features.type", {"orb", "sift", "fast_orb"}},
      {"features.pyramid", {"auto", "cascade", "direct"}},
      {"stereo.method", {"sparse", "bm", "sgbm"}},
      {"stereo.subpixel_method", {"parabola", "align", "auto"}},
      {"association.consistency", {"ransac", "clique", "both"}},
      {"motion.estimator", {"pnp", "alignment"}},
      {"backend.loss", {"huber", "cauchy", "none"}},
      {"backend.batch.loss", {"huber", "cauchy", "none"}},
      {"backend.stereo_residual", {"disparity", "right_column"}},
      {"backend.batch.stereo_residual", {"disparity", "right_column"}}};
  test::TempDir dir;
  for (const auto& [key, words] : choices) {
    std::string list;
    for (const std::string& word : words) {
      const std::string path = WriteKey(dir, key, word);
      EXPECT_EQ(ValuesOf(LoadOdometryOptions(path)).at(key), word);
      list += (list.empty() ? "" : ", ") + word;
    }
    const std::string path = WriteKey(dir, key, "surf");
    EXPECT_EQ(LoadError(path),
              path + ": key '" + key + "': must be one of {" + list + "}, got 'surf'");
  }
}

TEST(OdometryConfig, ErrorsNameTheFileAndKey) {
  test::TempDir dir;
  std::string path = WriteKey(dir, "keyframes.min_tracked", "-1");
  EXPECT_EQ(LoadError(path), path + ": config key 'keyframes.min_tracked': must be in [0, 10000]");
  path = WriteKey(dir, "odometry.seed", "-1");
  EXPECT_EQ(LoadError(path), path + ": config key 'odometry.seed': must be >= 0, got -1");
  path = WriteKey(dir, "window.sise", "4");
  EXPECT_NE(LoadError(path).find(path + ": key 'window.sise': unknown key"), std::string::npos);
  path = WriteKey(dir, "stereo.subpixel", "maybe");
  EXPECT_NE(LoadError(path).find(path + ": key 'stereo.subpixel': expected true or false"),
            std::string::npos);
}

// Every check of the options' Validate() functions, through the file: one bad value each and the
// exact message, which names the key (and the other key a bound refers to).
TEST(OdometryConfig, EveryValidationErrorNamesItsKey) {
  struct Case {
    std::string key, value, message;
  };
  std::vector<Case> cases = {
      {"features.max_features", "10", "must be in [50, 100000]"},
      {"features.scale_factor", "1.0", "must be in (1, 2]"},
      {"features.levels", "0", "must be in [1, 16]"},
      {"features.fast_threshold", "0", "must be in [1, 200]"},
      {"features.min_fast_threshold", "500", "must be in [1, features.fast_threshold]"},
      {"features.grid_cols", "0", "must be in [1, 100]"},
      {"features.grid_rows", "101", "must be in [1, 100]"},
      {"features.border_px", "-1", "must be in [0, 200]"},
      {"features.overlap_margin_px", "-1", "must be in [0, 1000]"},
      {"features.row_begin", "-1", "must be in [0, 100000]"},
      {"features.row_end", "200000", "must be 0 (the last row) or in (features.row_begin, 100000]"},
      {"stereo.row_tolerance_px", "-1.0", "must be in [0, 20]"},
      {"stereo.min_disparity_px", "0.0", "must be > 0 and below stereo.max_disparity_px"},
      {"stereo.max_disparity_px", "2000.0", "must be <= 1000"},
      {"stereo.max_descriptor_distance", "0", "must be in [1, 256]"},
      {"stereo.max_descriptor_distance_l2", "0.0", "must be positive"},
      {"stereo.ratio", "1.5", "must be in (0, 1]"},
      {"stereo.patch_radius", "0", "must be in [1, 15]"},
      {"stereo.max_depth_baselines", "1.0", "must be in (1, 10000]"},
      {"stereo.dense_block_size", "8", "must be odd and in [3, 31]"},
      {"association.search_radius_px", "0.0", "must be in (0, 500]"},
      {"association.wide_search_radius_px", "5.0",
       "must be >= association.search_radius_px and <= 2000"},
      {"association.min_guided_matches", "-1", "must be in [0, 10000]"},
      {"association.rematch_radius_px", "-1.0", "must be in [0, 500] (0: off)"},
      {"association.ratio", "0.0", "must be in (0, 1]"},
      {"association.max_hamming", "0", "must be in [1, 256]"},
      {"association.max_l2", "0.0", "must be positive"},
      {"association.clique_abs_tolerance_m", "0.0", "must be in (0, 10)"},
      {"association.clique_depth_tolerance_per_m2", "1.0", "must be in [0, 1)"},
      {"association.clique_max_nodes", "5", "must be in [10, 5000]"},
      {"motion.min_inliers", "3", "must be in [4, 1000]"},
      {"motion.ransac_iterations", "0", "must be in [1, 100000]"},
      {"motion.ransac_threshold_px", "0.0", "must be in (0, 50]"},
      {"motion.refine_rounds", "0", "must be in [1, 20]"},
      {"motion.refine_iterations", "0", "must be in [1, 100]"},
      {"frontend.threads", "3", "must be 1 or 2"},
      {"keyframes.min_tracked_ratio", "2.0", "must be in [0, 1]"},
      {"keyframes.min_tracked", "-1", "must be in [0, 10000]"},
      {"keyframes.max_frames_between", "0", "must be in [1, 1000]"},
      {"keyframes.max_distance_m", "0.0", "must be in (0, 1000]"},
      {"keyframes.every_frame_above_offset_px", "-0.1", "must be in [0, 100] (0: off)"},
      {"window.size", "1", "must be in [2, 50]"},
      {"window.fixed_keyframes", "0", "must be in [1, window.size - 1]"},
      {"window.solve_every", "0", "must be in [1, window.size - 1]"},
      {"window.apply_after_frames", "0", "must be in [1, 100]"},
      {"backend.disparity_offset_prior_sigma_px", "0.0", "must be in (0, 100]"},
      {"backend.disparity_offset_min_travel_baselines", "-1.0", "must be in [0, 1000]"},
      {"backend.time_offset_prior_sigma_ms", "0.0", "must be in (0, 100]"},
      {"backend.disparity_offset_profile_rows", "-1", "must be in [0, 32]"},
      {"backend.disparity_offset_profile_columns", "33", "must be in [0, 32]"},
      {"backend.disparity_field_prior_sigma_px", "0.0", "must be in (0, 100]"},
      {"backend.disparity_offset_px", "101", "must be in [-100, 100]"},
      {"backend.disparity_field_rows_px", "101", "must be in [-100, 100]"},
      {"backend.disparity_field_columns_px", "-101", "must be in [-100, 100]"},
      {"backend.batch.block_keyframes", "-1", "must be >= 0"},
      {"backend.batch.block_overlap", "0",
       "must be at least 1 and less than backend.batch.block_keyframes"},
      {"backend.batch.dense_schur_max_keyframes", "-1", "must be >= 0"}};
  for (const std::string prefix : {"backend.", "backend.batch."}) {
    const std::vector<Case> bundle = {
        {"max_iterations", "0", "must be at least 1"},
        {"loss_scale", "-1.0", "must be a positive number, got -1.000000"},
        {"alignment_weight", "-1.0", "must be a non-negative number"},
        {"alignment_min_disparity_px", "0.0", "must be a positive number, got 0.000000"},
        {"chi2_threshold", "-1.0", "must be a positive number, got -1.000000"},
        {"chi2_threshold_mono", "0.0", "must be a positive number, got 0.000000"},
        {"outlier_rounds", "-1", "must be >= 0"},
        {"refine_iterations_after_culling", "-1", "must be >= 0"},
        {"num_threads", "0", "must be at least 1"},
        {"disparity_sigma_ratio", "0.0", "must be a positive number, got 0.000000"},
        {"min_landmark_depth", "0.0", "must be a positive number, got 0.000000"},
        {"max_landmark_depth", "0.05", "must exceed " + prefix + "min_landmark_depth"}};
    for (const Case& c : bundle) cases.push_back({prefix + c.key, c.value, c.message});
  }
  test::TempDir dir;
  for (const Case& c : cases) {
    const std::string path = WriteKey(dir, c.key, c.value);
    EXPECT_EQ(LoadError(path), path + ": config key '" + c.key + "': " + c.message);
  }
}

// A backend section is validated as soon as its keys are read: its errors come before those of
// unknown keys and of the other sections.
TEST(OdometryConfig, BackendErrorsComeFirst) {
  test::TempDir dir;
  const std::string path = dir / "c.yaml";
  std::ofstream(path) << "%YAML:1.0\nwindow:\n  size: 1\nbackend:\n  max_iterations: 0\n"
                         "  sise: 3\n";
  EXPECT_EQ(LoadError(path), path + ": config key 'backend.max_iterations': must be at least 1");
}

// Options changed after loading (command-line flags) or built in code are reported by key too.
TEST(OdometryConfig, ValidateOdometryOptionsNamesTheKey) {
  OdometryOptions options;
  EXPECT_NO_THROW(ValidateOdometryOptions(options));
  const auto error = [](const OdometryOptions& o) {
    try {
      ValidateOdometryOptions(o);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  options.window.solve_every = 8;
  EXPECT_EQ(error(options), "config key 'window.solve_every': must be in [1, window.size - 1]");
  options = OdometryOptions();
  options.batch.bundle.max_landmark_depth = 0.05;
  EXPECT_EQ(error(options),
            "config key 'backend.batch.max_landmark_depth': must exceed "
            "backend.batch.min_landmark_depth");
  options = OdometryOptions();
  options.optimizer.max_solver_time_s = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(error(options),
            "config key 'backend.max_solver_time_s': must be finite (<= 0 disables the limit)");
  options = OdometryOptions();
  options.frontend.threads = 0;
  EXPECT_EQ(error(options), "config key 'frontend.threads': must be 1 or 2");
  // The options' own Validate() names no key: the field's address is all it knows.
  try {
    options.Validate();
    FAIL() << "expected OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &options.frontend.threads);
    EXPECT_STREQ(e.what(), "must be 1 or 2");
  }
}

TEST(OdometryConfig, PresetsLoad) {
  for (const char* name : {"fast", "accurate", "pnp", "far_field"}) {
    EXPECT_NO_THROW(LoadOdometryOptions(test::SourceDir() + "/configs/" + name + ".yaml")) << name;
  }
  const OdometryOptions pnp = LoadOdometryOptions(test::SourceDir() + "/configs/pnp.yaml");
  EXPECT_EQ(pnp.mode, OdometryMode::kPnp);
}

TEST(OdometryConfig, WrittenConfigReadsBackAsItsOptions) {
  test::TempDir dir;
  const auto reread = [&](const OdometryOptions& options, const std::string& comment) {
    const std::string path = dir / "written.yaml";
    std::ofstream(path) << OdometryConfigYaml(options, comment);
    return ValuesOf(LoadOdometryOptions(path));
  };
  EXPECT_EQ(reread(OdometryOptions(), ""), ValuesOf(OdometryOptions()));
  // Numbers that need every digit, enums, bools, integers and the nested batch section.
  OdometryOptions o = LoadOdometryOptions(test::SourceDir() + "/configs/accurate.yaml");
  o.mode = OdometryMode::kPnp;
  o.seed = 12345;
  o.disparity_offset.offset_px = -1.1796775719152914;
  o.disparity_offset.field_rows_px = 0.1;
  o.disparity_offset.field_columns_px = 1e-7;
  o.batch.bundle.loss = RobustLoss::kCauchy;
  o.disparity_offset.estimate = false;
  ValidateOdometryOptions(o);
  EXPECT_EQ(reread(o, "one\n\nthree"), ValuesOf(o));
  EXPECT_EQ(LoadOdometryOptions(dir / "written.yaml").disparity_offset.offset_px,
            -1.1796775719152914);

  // The comment: after the %YAML line, each line behind "# ", wrapped at spaces to 100 columns.
  const std::string words(60, 'w');
  const std::string text = OdometryConfigYaml(o, "first line\n" + words + " " + words);
  std::istringstream lines(text);
  std::vector<std::string> head(4);
  for (std::string& line : head) std::getline(lines, line);
  EXPECT_EQ(head[0], "%YAML:1.0");
  EXPECT_EQ(head[1], "# first line");
  EXPECT_EQ(head[2], "# " + words);
  EXPECT_EQ(head[3], "# " + words);
  for (std::string line; std::getline(lines, line);) EXPECT_LE(line.size(), 100u) << line;
}

}  // namespace
}  // namespace stereovo
