#include "test_support.h"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>

#include <gtest/gtest.h>

namespace stereovo::test {

std::string SourceDir() { return STEREOVO_SOURCE_DIR; }
std::string StereovoBinary() { return STEREOVO_BINARY; }

std::string SharedDataDir() {
  return std::filesystem::weakly_canonical(std::filesystem::path(SourceDir()) / ".." / "shared" /
                                           "data")
      .string();
}

bool InCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::strcmp(ci, "true") == 0;
}

bool SharedDataAvailable(const std::string& path) {
  std::error_code ec;
  return std::filesystem::exists(path, ec);
}

TempDir::TempDir() {
  std::random_device rd;
  const auto base = std::filesystem::temp_directory_path();
  for (int attempt = 0; attempt < 100; ++attempt) {
    const auto candidate = base / ("stereovo_test_" + std::to_string(rd()));
    std::error_code ec;
    if (std::filesystem::create_directory(candidate, ec)) {
      path_ = candidate.string();
      return;
    }
  }
  std::abort();
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

int RunShell(const std::string& command, std::string* output) {
  output->clear();
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) return -1;
  std::array<char, 4096> buf;
  size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) output->append(buf.data(), n);
  const int status = pclose(pipe);
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  if (WIFSIGNALED(status)) return 128 + WTERMSIG(status);
  return -1;
}

void WriteTextFile(const std::string& path, const std::string& text) {
  std::ofstream(path, std::ios::binary) << text;
}

nlohmann::ordered_json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    ADD_FAILURE() << path << ": cannot open the JSON file";
    return nullptr;
  }
  try {
    return nlohmann::ordered_json::parse(in);
  } catch (const nlohmann::ordered_json::parse_error& e) {
    ADD_FAILURE() << path << ": not valid JSON: " << e.what();
    return nullptr;
  }
}

std::vector<std::string> JsonKeys(const nlohmann::ordered_json& object) {
  std::vector<std::string> keys;
  if (!object.is_object()) return keys;
  for (const auto& item : object.items()) keys.push_back(item.key());
  return keys;
}

std::vector<Pose> StraightDrive(int frames, double scale) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(0.0, 0.0, scale * i);
    poses.push_back(T);
  }
  return poses;
}

std::map<std::string, std::string> YamlKeyValues(const std::string& path) {
  std::ifstream in(path);
  std::map<std::string, std::string> values;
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
    const std::string text = line.substr(value);
    EXPECT_TRUE(values.emplace(key + name, text == "\"\"" ? "" : text).second)
        << "listed twice: " << key + name;
  }
  return values;
}

}  // namespace stereovo::test
