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

// A bad value in an options struct, thrown by its Validate() and naming the field by address, so
// that key names are written only in the key tables that bind fields to keys
// (backend/odometry_config.cc, synth/synthetic_config.cc): a table's loader catches it and throws
// ThrowConfigError with the field's key. `other` is a second field the message refers to; each
// "{other}" in the message stands for that field's key. Uncaught (options validated without a
// key table), what() is the message with "{other}" read as "another option".
class OptionError : public InputError {
 public:
  OptionError(const void* field, const std::string& message, const void* other = nullptr);
  const void* field() const { return field_; }
  const void* other() const { return other_; }
  // The message with each "{other}" replaced by `other_name`.
  std::string Message(const std::string& other_name) const;

 private:
  const void* field_;
  const void* other_;
  std::string message_;
};

[[noreturn]] void ThrowOptionError(const void* field, const std::string& message,
                                   const void* other = nullptr);

}  // namespace stereovo
