#include "core/config/yaml_file.h"

#include <filesystem>

#include "core/config/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

bool OpenYamlFile(const std::string& path, cv::FileStorage* storage) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) ThrowInputError(path, 0, "file is missing");
  std::string text = ReadFileText(path);
  if (text.rfind("%YAML", 0) != 0) text = "%YAML:1.0\n" + text;
  // Only the directive (and blank lines): nothing to parse.
  if (text.find_first_not_of(" \t\r\n", text.find('\n')) == std::string::npos) return false;
  try {
    if (!storage->open(
            text, cv::FileStorage::READ | cv::FileStorage::MEMORY | cv::FileStorage::FORMAT_YAML)) {
      ThrowInputError(path, 0, "cannot read file");
    }
  } catch (const cv::Exception& e) {
    ThrowInputError(path, 0, "not valid YAML: " + e.err);
  } catch (const std::exception& e) {
    // The parser also lets other exceptions through, e.g. std::length_error for an empty key
    // ("  : value"), found by tests/fuzz/config_fuzzer.
    ThrowInputError(path, 0, std::string("not valid YAML (") + e.what() + ")");
  }
  return true;
}

}  // namespace stereovo
