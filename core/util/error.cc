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

}  // namespace stereovo
