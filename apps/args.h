#pragma once

#include <map>
#include <string>
#include <vector>

namespace stereovo {

// Minimal "--flag value" / "--switch" parser for the subcommands. Unknown flags and missing
// values throw InputError, so a typo never runs a long job with defaults.
class Args {
 public:
  // `flags` take a value, `switches` do not; `repeatable` flags may appear several times.
  Args(int argc, char** argv, const std::vector<std::string>& flags,
       const std::vector<std::string>& switches,
       const std::vector<std::string>& repeatable = {});

  bool Has(const std::string& name) const;
  std::string Get(const std::string& name, const std::string& fallback = "") const;
  std::string Require(const std::string& name) const;
  std::vector<std::string> GetAll(const std::string& name) const;
  int GetInt(const std::string& name, int fallback) const;
  double GetDouble(const std::string& name, double fallback) const;
  bool Switch(const std::string& name) const { return Has(name); }
  // Comma-separated numbers ("10,20,30").
  std::vector<double> GetDoubleList(const std::string& name) const;

 private:
  std::map<std::string, std::vector<std::string>> values_;
};

}  // namespace stereovo
