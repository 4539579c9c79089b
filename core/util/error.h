#pragma once

#include <stdexcept>
#include <string>

namespace stereovo {

// Invalid input (a missing or malformed file, a bad config value, an unwritable output).
// The command line reports what() as one line and exits with status 2.
class InputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "path:line: message" (line omitted when 0).
std::string WhereMessage(const std::string& path, int line, const std::string& message);

[[noreturn]] void ThrowInputError(const std::string& path, int line, const std::string& message);

// Throws InputError "config key 'name': message", for the options' Validate(); the loader of a
// configuration file puts the file name in front.
[[noreturn]] void ThrowConfigError(const std::string& key, const std::string& message);

}  // namespace stereovo
