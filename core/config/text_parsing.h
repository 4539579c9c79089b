#pragma once

#include <cstdint>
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

// Parses a time in seconds written as a plain decimal ("1403715273.262142976", "-0.5", "12")
// into integer nanoseconds, exactly: digits after the ninth decimal must be zeros. False for
// anything else (an exponent, text, more than 9.2e9 s).
bool ParseDecimalSecondsAsNs(const std::string& token, int64_t* ns);

// Parses a plain non-negative integer of digits only ("1403715273262142976") that fits int64_t.
bool ParseNonNegativeInt64(const std::string& token, int64_t* value);

// Splits a line on commas, trimming spaces and tabs around each field ("a, b,c" -> a|b|c).
std::vector<std::string> SplitCommas(const std::string& line);

// The whole content of a file, byte for byte. Throws InputError naming the file when it cannot
// be opened or read.
std::string ReadFileText(const std::string& path);

// Reads a whole text file into lines (without line terminators; '\r' stripped).
// Throws InputError naming the file when it cannot be opened.
std::vector<std::string> ReadLines(const std::string& path);

// True when the line holds nothing but whitespace.
bool IsBlank(const std::string& line);

// True when the first character that is not a space or tab is '#'.
bool IsComment(const std::string& line);

}  // namespace stereovo
