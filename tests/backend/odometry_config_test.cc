#include "backend/odometry_config.h"

#include <fstream>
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

// The dotted keys that a YAML file of nested maps sets ("backend.batch.loss"), comments and
// the directive skipped; enough for the configs/ files.
std::set<std::string> KeysOfYaml(const std::string& path) {
  std::ifstream in(path);
  std::set<std::string> keys;
  std::vector<std::pair<size_t, std::string>> sections;  // indentation, name
  std::string line;
  while (std::getline(in, line)) {
    const size_t indent = line.find_first_not_of(' ');
    if (indent == std::string::npos || line[indent] == '#' || line[indent] == '%') continue;
    const size_t colon = line.find(':', indent);
    if (colon == std::string::npos) continue;
    while (!sections.empty() && sections.back().first >= indent) sections.pop_back();
    const std::string name = line.substr(indent, colon - indent);
    const size_t value = line.find_first_not_of(' ', colon + 1);
    if (value == std::string::npos || line[value] == '#') {
      sections.emplace_back(indent, name);
      continue;
    }
    std::string key;
    for (const auto& section : sections) key += section.second + ".";
    keys.insert(key + name);
  }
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
  EXPECT_EQ(LoadError(path), path + ": config key 'odometry.seed': must be >= 0");
  path = WriteKey(dir, "window.sise", "4");
  EXPECT_NE(LoadError(path).find(path + ": key 'window.sise': unknown key"), std::string::npos);
  path = WriteKey(dir, "stereo.subpixel", "maybe");
  EXPECT_NE(LoadError(path).find(path + ": key 'stereo.subpixel': expected true or false"),
            std::string::npos);
}

TEST(OdometryConfig, PresetsLoad) {
  for (const char* name : {"fast", "accurate", "pnp", "far_field"}) {
    EXPECT_NO_THROW(LoadOdometryOptions(test::SourceDir() + "/configs/" + name + ".yaml")) << name;
  }
  const OdometryOptions pnp = LoadOdometryOptions(test::SourceDir() + "/configs/pnp.yaml");
  EXPECT_EQ(pnp.mode, OdometryMode::kPnp);
}

}  // namespace
}  // namespace stereovo
