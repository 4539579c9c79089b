#pragma once

#include <array>
#include <string>
#include <vector>

namespace stereovo {

// The words of an enumeration, for configuration files, command-line flags and reports. Each
// enum declares its one table beside it, as a function found by argument-dependent lookup:
//
//   enum class StereoMethod { kSparse, kBm, kSgbm };
//   constexpr std::array<EnumName<StereoMethod>, 3> EnumNames(StereoMethod) {
//     return {{{StereoMethod::kSparse, "sparse"}, {StereoMethod::kBm, "bm"}, ...}};
//   }
//
// Names are parsed once, where the configuration is read; algorithms compare enumerators.
template <typename Enum>
struct EnumName {
  Enum value;
  const char* name;
};

// The word for `value` ("?" for a value outside the table).
template <typename Enum>
const char* ToName(Enum value) {
  for (const EnumName<Enum>& entry : EnumNames(value)) {
    if (entry.value == value) return entry.name;
  }
  return "?";
}

// Sets *value and returns true when `name` is one of the words, exactly.
template <typename Enum>
bool FromName(const std::string& name, Enum* value) {
  for (const EnumName<Enum>& entry : EnumNames(Enum{})) {
    if (name == entry.name) {
      *value = entry.value;
      return true;
    }
  }
  return false;
}

// All the words, in table order.
template <typename Enum>
std::vector<std::string> AllNames() {
  std::vector<std::string> names;
  for (const EnumName<Enum>& entry : EnumNames(Enum{})) names.push_back(entry.name);
  return names;
}

}  // namespace stereovo
