#pragma once

#include <string>
#include <vector>

namespace stereovo {

// Splits a line on whitespace.
std::vector<std::string> SplitWhitespace(const std::string& line);

// Parses a finite double; false on text, trailing garbage, NaN or infinity.
bool ParseFiniteDouble(const std::string& token, double* value);

// Parses every token of `line` as a finite double. On failure returns false and sets *bad_token.
bool ParseNumbers(const std::vector<std::string>& tokens, std::vector<double>* values,
                  std::string* bad_token);

// Reads a whole text file into lines (without line terminators; '\r' stripped).
// Throws InputError naming the file when it cannot be opened.
std::vector<std::string> ReadLines(const std::string& path);

// True when the line holds nothing but whitespace.
bool IsBlank(const std::string& line);

}  // namespace stereovo
