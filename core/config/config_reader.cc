#include "core/config/config_reader.h"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <sstream>

#include <opencv2/core.hpp>

#include "core/config/yaml_file.h"
#include "core/util/error.h"

namespace stereovo {

ConfigReader::ConfigReader() = default;
ConfigReader::~ConfigReader() = default;
ConfigReader::ConfigReader(ConfigReader&&) noexcept = default;
ConfigReader& ConfigReader::operator=(ConfigReader&&) noexcept = default;

ConfigReader ConfigReader::FromFile(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    ThrowInputError(path, 0, "configuration file is missing");
  }
  ConfigReader reader;
  reader.path_ = path;
  reader.storage_ = std::make_unique<cv::FileStorage>();
  if (!OpenYamlFile(path, reader.storage_.get())) {
    reader.storage_.reset();  // only the directive: an empty configuration
    return reader;
  }
  const cv::FileNode root = reader.storage_->root();
  if (!root.empty() && !root.isMap() && !root.isNone()) {
    ThrowInputError(path, 0, "the configuration must be a map of sections");
  }
  return reader;
}

void ConfigReader::Fail(const std::string& key, const std::string& message) const {
  ThrowInputError(path_.empty() ? "config" : path_, 0, "key '" + key + "': " + message);
}

bool ConfigReader::Find(const std::string& key, std::string* text, bool* is_number,
                        double* number) {
  known_.insert(key);
  if (!storage_) return false;
  cv::FileNode node = storage_->root();
  std::stringstream parts(key);
  std::string part;
  while (std::getline(parts, part, '.')) {
    if (!node.isMap()) return false;
    node = node[part];
    if (node.empty() || node.isNone()) return false;
  }
  if (node.isMap() || node.isSeq()) Fail(key, "expected a single value, found a list or map");
  if (node.isInt() || node.isReal()) {
    *is_number = true;
    *number =
        node.isInt() ? static_cast<double>(static_cast<int>(node)) : static_cast<double>(node);
    std::ostringstream s;
    s << *number;
    *text = s.str();
  } else {
    *is_number = false;
    // cv::FileStorage keeps a trailing "# comment" in plain scalars; YAML says it is a comment.
    std::string value = static_cast<std::string>(node);
    for (size_t hash = value.find('#'); hash != std::string::npos;
         hash = value.find('#', hash + 1)) {
      if (hash > 0 && (value[hash - 1] == ' ' || value[hash - 1] == '\t')) {
        value.erase(hash);
        break;
      }
    }
    value.erase(value.find_last_not_of(" \t") + 1);
    *text = value;
  }
  return true;
}

void ConfigReader::Get(const std::string& key, int* value) {
  std::string text;
  bool is_number = false;
  double number = 0.0;
  if (!Find(key, &text, &is_number, &number)) return;
  if (!is_number || number != std::floor(number))
    Fail(key, "expected an integer, got '" + text + "'");
  // Converting a double outside the int range is undefined behaviour: reject it first.
  if (!(number >= std::numeric_limits<int>::min() && number <= std::numeric_limits<int>::max())) {
    Fail(key, "integer out of range, got '" + text + "'");
  }
  *value = static_cast<int>(number);
}

void ConfigReader::Get(const std::string& key, uint64_t* value) {
  int number = static_cast<int>(*value);
  Get(key, &number);
  if (number < 0) ThrowConfigError(key, "must be >= 0, got " + std::to_string(number));
  *value = static_cast<uint64_t>(number);
}

void ConfigReader::Get(const std::string& key, double* value) {
  std::string text;
  bool is_number = false;
  double number = 0.0;
  if (!Find(key, &text, &is_number, &number)) return;
  if (!is_number || !std::isfinite(number)) Fail(key, "expected a number, got '" + text + "'");
  *value = number;
}

void ConfigReader::Get(const std::string& key, bool* value) {
  std::string text;
  bool is_number = false;
  double number = 0.0;
  if (!Find(key, &text, &is_number, &number)) return;
  if (is_number && (number == 0.0 || number == 1.0)) {
    *value = number == 1.0;
  } else if (text == "true" || text == "True" || text == "on") {
    *value = true;
  } else if (text == "false" || text == "False" || text == "off") {
    *value = false;
  } else {
    Fail(key, "expected true or false, got '" + text + "'");
  }
}

void ConfigReader::Get(const std::string& key, std::string* value) {
  std::string text;
  bool is_number = false;
  double number = 0.0;
  if (!Find(key, &text, &is_number, &number)) return;
  if (is_number) Fail(key, "expected a word, got the number " + text);
  *value = text;
}

void ConfigReader::GetChoice(const std::string& key, const std::vector<std::string>& allowed,
                             std::string* value) {
  std::string text = *value;
  Get(key, &text);
  bool ok = false;
  std::string list;
  for (const std::string& a : allowed) {
    ok = ok || a == text;
    list += (list.empty() ? "" : ", ") + a;
  }
  if (!ok) Fail(key, "must be one of {" + list + "}, got '" + text + "'");
  *value = text;
}

void ConfigReader::RejectUnknownKeys() const {
  if (!storage_) return;
  std::function<void(const cv::FileNode&, const std::string&)> walk =
      [&](const cv::FileNode& node, const std::string& prefix) {
        for (const std::string& name : node.keys()) {
          const std::string key = prefix.empty() ? name : prefix + "." + name;
          const cv::FileNode child = node[name];
          if (child.isMap()) {
            walk(child, key);
          } else if (!known_.count(key)) {
            Fail(key, "unknown key (see configs/kitti.yaml for the accepted keys)");
          }
        }
      };
  const cv::FileNode root = storage_->root();
  if (root.isMap()) walk(root, "");
}

}  // namespace stereovo
