#include "core/util/error.h"

namespace stereovo {

std::string WhereMessage(const std::string& path, int line, const std::string& message) {
  std::string where = path;
  if (line > 0) where += ":" + std::to_string(line);
  return where + ": " + message;
}

void ThrowInputError(const std::string& path, int line, const std::string& message) {
  throw InputError(WhereMessage(path, line, message));
}

void ThrowConfigError(const std::string& key, const std::string& message) {
  throw InputError("config key '" + key + "': " + message);
}

namespace {

std::string ReplaceOther(std::string message, const std::string& other_name) {
  const std::string marker = "{other}";
  for (size_t at = message.find(marker); at != std::string::npos;
       at = message.find(marker, at + other_name.size())) {
    message.replace(at, marker.size(), other_name);
  }
  return message;
}

}  // namespace

OptionError::OptionError(const void* field, const std::string& message, const void* other)
    : InputError(ReplaceOther(message, "another option")),
      field_(field),
      other_(other),
      message_(message) {}

std::string OptionError::Message(const std::string& other_name) const {
  return ReplaceOther(message_, other_name);
}

void ThrowOptionError(const void* field, const std::string& message, const void* other) {
  throw OptionError(field, message, other);
}

}  // namespace stereovo
