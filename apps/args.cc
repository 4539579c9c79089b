#include "apps/args.h"

#include <algorithm>

#include "core/io/text_parsing.h"
#include "core/util/error.h"

namespace stereovo {

Args::Args(int argc, char** argv, const std::vector<std::string>& flags,
           const std::vector<std::string>& switches, const std::vector<std::string>& repeatable) {
  auto contains = [](const std::vector<std::string>& v, const std::string& s) {
    return std::find(v.begin(), v.end(), s) != v.end();
  };
  for (int i = 0; i < argc; ++i) {
    std::string arg = argv[i];
    if (arg.rfind("--", 0) != 0) throw InputError("unexpected argument '" + arg + "'");
    std::string name = arg.substr(2);
    std::string value;
    bool inline_value = false;
    const size_t eq = name.find('=');
    if (eq != std::string::npos) {
      value = name.substr(eq + 1);
      name = name.substr(0, eq);
      inline_value = true;
    }
    if (contains(switches, name)) {
      if (inline_value) throw InputError("--" + name + " takes no value");
      values_[name].push_back("");
      continue;
    }
    if (!contains(flags, name) && !contains(repeatable, name)) {
      throw InputError("unknown option '--" + name + "' (see --help)");
    }
    if (!inline_value) {
      if (i + 1 >= argc) throw InputError("--" + name + " needs a value");
      value = argv[++i];
    }
    if (values_.count(name) && !contains(repeatable, name)) {
      throw InputError("--" + name + " given twice");
    }
    values_[name].push_back(value);
  }
}

bool Args::Has(const std::string& name) const { return values_.count(name) > 0; }

std::string Args::Get(const std::string& name, const std::string& fallback) const {
  const auto it = values_.find(name);
  return it == values_.end() ? fallback : it->second.front();
}

std::string Args::Require(const std::string& name) const {
  if (!Has(name)) throw InputError("--" + name + " is required (see --help)");
  return Get(name);
}

std::vector<std::string> Args::GetAll(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int Args::GetInt(const std::string& name, int fallback) const {
  if (!Has(name)) return fallback;
  double v = 0.0;
  const std::string text = Get(name);
  // Range first: converting a double outside long long's range is undefined behaviour.
  if (!ParseFiniteDouble(text, &v) || v < -2e9 || v > 2e9 ||
      v != static_cast<double>(static_cast<long long>(v))) {
    throw InputError("--" + name + " expects an integer, got '" + text + "'");
  }
  return static_cast<int>(v);
}

double Args::GetDouble(const std::string& name, double fallback) const {
  if (!Has(name)) return fallback;
  double v = 0.0;
  const std::string text = Get(name);
  if (!ParseFiniteDouble(text, &v)) {
    throw InputError("--" + name + " expects a number, got '" + text + "'");
  }
  return v;
}

std::vector<double> Args::GetDoubleList(const std::string& name) const {
  const std::string text = Get(name);
  std::vector<double> values;
  size_t start = 0;
  while (start <= text.size()) {
    const size_t comma = std::min(text.find(',', start), text.size());
    double v = 0.0;
    if (!ParseFiniteDouble(text.substr(start, comma - start), &v)) {
      throw InputError("--" + name + " expects comma-separated numbers, got '" + text + "'");
    }
    values.push_back(v);
    start = comma + 1;
  }
  return values;
}

}  // namespace stereovo
