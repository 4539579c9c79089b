#pragma once

#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/geometry/se3.h"

namespace stereovo::test {

// A straight drive of `frames` poses along z, `scale` metres apart.
std::vector<Pose> StraightDrive(int frames, double scale);

// Absolute path of the project's source tree and of the built stereovo binary.
std::string SourceDir();
std::string StereovoBinary();

// ../shared/data relative to the project root.
std::string SharedDataDir();

// True when `path` exists. Otherwise: under CI=true the calling test fails; elsewhere it is
// skipped with a visible message. Tests use it through STEREOVO_REQUIRE_SHARED_DATA(path).
bool SharedDataAvailable(const std::string& path);

// A fresh, empty temporary folder removed when the object goes out of scope.
class TempDir {
 public:
  TempDir();
  ~TempDir();
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  const std::string& path() const { return path_; }
  std::string operator/(const std::string& name) const { return path_ + "/" + name; }

 private:
  std::string path_;
};

// Writes `text` to the file at `path` (replacing it).
void WriteTextFile(const std::string& path, const std::string& text);

// Runs a shell command line; returns the exit status and fills the combined stdout+stderr.
int RunShell(const std::string& command, std::string* output);

// The JSON document in file `path`, keys in file order. A missing file or a parse error fails
// the calling test (naming the file and the parser's message) and gives null.
nlohmann::ordered_json ReadJsonFile(const std::string& path);

// The keys of a JSON object in their order (empty for anything else).
std::vector<std::string> JsonKeys(const nlohmann::ordered_json& object);

// The dotted keys that a YAML file of nested maps sets ("backend.batch.loss"), with their values
// as written ("" read as the empty string); comments and the directive skipped. Enough for the
// configs/ files; a key listed twice fails the calling test.
std::map<std::string, std::string> YamlKeyValues(const std::string& path);

}  // namespace stereovo::test

// Skips (or, under CI=true, fails) the current test when shared data is missing.
#define STEREOVO_REQUIRE_SHARED_DATA(path)                                 \
  do {                                                                     \
    if (!::stereovo::test::SharedDataAvailable(path)) {                    \
      if (::stereovo::test::InCi()) {                                      \
        FAIL() << "shared data missing under CI=true: " << (path);         \
      } else {                                                             \
        GTEST_SKIP() << "shared data not found, test skipped: " << (path); \
      }                                                                    \
    }                                                                      \
  } while (0)

namespace stereovo::test {
bool InCi();
}
