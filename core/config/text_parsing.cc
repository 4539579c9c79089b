#include "core/config/text_parsing.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/util/error.h"

namespace stereovo {

std::vector<std::string> SplitWhitespace(const std::string& line) {
  std::vector<std::string> tokens;
  std::istringstream in(line);
  std::string token;
  while (in >> token) tokens.push_back(token);
  return tokens;
}

bool ParseFiniteDouble(const std::string& token, double* value) {
  if (token.empty()) return false;
  const char* begin = token.c_str();
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(begin, &end);
  if (end != begin + token.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseNumbers(const std::vector<std::string>& tokens, std::vector<double>* values,
                  std::string* bad_token) {
  values->clear();
  values->reserve(tokens.size());
  for (const std::string& t : tokens) {
    double v = 0.0;
    if (!ParseFiniteDouble(t, &v)) {
      *bad_token = t;
      return false;
    }
    values->push_back(v);
  }
  return true;
}

bool ParseNonNegativeInt64(const std::string& token, int64_t* value) {
  if (token.empty()) return false;
  constexpr int64_t kMax = std::numeric_limits<int64_t>::max();
  int64_t v = 0;
  for (const char c : token) {
    if (c < '0' || c > '9') return false;
    const int digit = c - '0';
    if (v > (kMax - digit) / 10) return false;
    v = v * 10 + digit;
  }
  *value = v;
  return true;
}

bool ParseDecimalSecondsAsNs(const std::string& token, int64_t* ns) {
  size_t pos = 0;
  const bool negative = !token.empty() && token[0] == '-';
  if (!token.empty() && (token[0] == '-' || token[0] == '+')) pos = 1;
  const size_t dot = token.find('.', pos);
  const std::string whole =
      token.substr(pos, dot == std::string::npos ? std::string::npos : dot - pos);
  std::string fraction = dot == std::string::npos ? "" : token.substr(dot + 1);
  if (whole.empty() && fraction.empty()) return false;
  // Decimals beyond the ninth must be zeros for the value to be a whole number of nanoseconds.
  while (fraction.size() > 9 && fraction.back() == '0') fraction.pop_back();
  if (fraction.size() > 9) return false;
  for (const char c : fraction) {
    if (c < '0' || c > '9') return false;
  }
  int64_t seconds = 0;
  if (!whole.empty() && !ParseNonNegativeInt64(whole, &seconds)) return false;
  int64_t nanos = 0;
  if (!fraction.empty()) {
    ParseNonNegativeInt64(fraction + std::string(9 - fraction.size(), '0'), &nanos);
  }
  constexpr int64_t kNsPerSecond = 1000000000;
  if (seconds > (std::numeric_limits<int64_t>::max() - nanos) / kNsPerSecond) return false;
  const int64_t total = seconds * kNsPerSecond + nanos;
  *ns = negative ? -total : total;
  return true;
}

std::vector<std::string> SplitCommas(const std::string& line) {
  std::vector<std::string> fields;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    const std::string field =
        line.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    const size_t first = field.find_first_not_of(" \t");
    const size_t last = field.find_last_not_of(" \t");
    fields.push_back(first == std::string::npos ? "" : field.substr(first, last - first + 1));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return fields;
}

std::string ReadFileText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) ThrowInputError(path, 0, "cannot open file");
  std::stringstream text;
  text << in.rdbuf();
  if (in.bad()) ThrowInputError(path, 0, "cannot read file");
  return text.str();
}

std::vector<std::string> ReadLines(const std::string& path) {
  std::ifstream in(path);
  if (!in) ThrowInputError(path, 0, "cannot open file");
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    lines.push_back(line);
  }
  if (in.bad()) ThrowInputError(path, 0, "read error");
  return lines;
}

bool IsBlank(const std::string& line) {
  return line.find_first_not_of(" \t\r\n") == std::string::npos;
}

bool IsComment(const std::string& line) {
  const size_t p = line.find_first_not_of(" \t");
  return p != std::string::npos && line[p] == '#';
}

}  // namespace stereovo
