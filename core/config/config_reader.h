#pragma once

#include <charconv>
#include <cstdint>
#include <memory>
#include <set>
#include <string>
#include <type_traits>
#include <vector>

#include "core/util/enum_names.h"
#include "core/util/error.h"  // ThrowConfigError

namespace cv {
class FileStorage;
}

namespace stereovo {

// Typed access to a YAML configuration (read with cv::FileStorage). Keys are dotted paths into
// nested maps ("features.max_features"). Every Get() marks its key as known; after all the
// components have read their keys, RejectUnknownKeys() names any key nobody asked for, so a typo
// never passes silently. A key that is absent leaves the default in place. Type errors throw
// InputError naming the file and the key.
class ConfigReader {
 public:
  ConfigReader();  // empty configuration: every Get() keeps the default
  ~ConfigReader();
  ConfigReader(ConfigReader&&) noexcept;
  ConfigReader& operator=(ConfigReader&&) noexcept;

  // Throws InputError when the file is missing or is not valid YAML.
  static ConfigReader FromFile(const std::string& path);

  void Get(const std::string& key, int* value);
  // A seed: an integer from 0 to INT_MAX (a negative one is rejected).
  void Get(const std::string& key, uint64_t* value);
  void Get(const std::string& key, double* value);
  void Get(const std::string& key, bool* value);
  void Get(const std::string& key, std::string* value);
  // A string that must be one of `allowed`.
  void GetChoice(const std::string& key, const std::vector<std::string>& allowed,
                 std::string* value);
  // An enumeration, by one of its words (core/util/enum_names.h); the same messages as
  // GetChoice().
  template <typename Enum, typename = std::enable_if_t<std::is_enum_v<Enum>>>
  void Get(const std::string& key, Enum* value) {
    std::string word = ToName(*value);
    GetChoice(key, AllNames<Enum>(), &word);
    FromName(word, value);
  }

  void RejectUnknownKeys() const;
  const std::string& path() const { return path_; }

 private:
  // Returns the node's scalar text or number, or false when the key is absent.
  bool Find(const std::string& key, std::string* text, bool* is_number, double* number);
  [[noreturn]] void Fail(const std::string& key, const std::string& message) const;

  std::string path_;
  std::unique_ptr<cv::FileStorage> storage_;
  std::set<std::string> known_;
};

// A key's value as a configuration file writes it: enums by name, bools as true/false, numbers
// in the shortest form that reads back exactly (std::to_chars). For the key tables' listings.
template <typename T>
std::string ConfigValueText(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return ToName(value);
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else if constexpr (std::is_same_v<T, std::string>) {
    return value;
  } else {
    char text[32];
    const std::to_chars_result end = std::to_chars(text, text + sizeof(text), value);
    return std::string(text, end.ptr);
  }
}

}  // namespace stereovo
