#pragma once

#include <cstdint>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace stereovo {

// A JSON value built in memory and written out with Dump(): null, bool, number, string, array or
// object. Object keys keep their insertion order. Non-finite numbers are written as null, so the
// output is always valid JSON; doubles are written with the shortest text that reads back to the
// same value.
class JsonValue {
 public:
  enum class Type { kNull, kBool, kInteger, kNumber, kString, kArray, kObject };

  JsonValue() = default;  // null
  JsonValue(std::nullptr_t) {}
  JsonValue(bool b) : type_(Type::kBool), bool_(b) {}
  JsonValue(double d) : type_(Type::kNumber), number_(d) {}
  template <typename T,
            std::enable_if_t<std::is_integral_v<T> && !std::is_same_v<T, bool>, int> = 0>
  JsonValue(T i) : type_(Type::kInteger), integer_(static_cast<int64_t>(i)) {}
  JsonValue(const char* s) : type_(Type::kString), string_(s) {}
  JsonValue(std::string s) : type_(Type::kString), string_(std::move(s)) {}

  static JsonValue Object();
  static JsonValue Array();
  template <typename T>
  static JsonValue ArrayOf(const std::vector<T>& values) {
    JsonValue a = Array();
    for (const T& v : values) a.Append(JsonValue(v));
    return a;
  }

  Type type() const { return type_; }
  bool is_null() const { return type_ == Type::kNull; }

  // Object: sets `key` (replacing an existing value in place). Turns a null value into an object.
  JsonValue& Set(const std::string& key, JsonValue value);
  // Object: the value of `key`, or nullptr.
  const JsonValue* Find(const std::string& key) const;
  const std::vector<std::pair<std::string, JsonValue>>& members() const { return members_; }

  // Array: appends. Turns a null value into an array.
  JsonValue& Append(JsonValue value);
  const std::vector<JsonValue>& elements() const { return elements_; }

  // indent > 0: pretty-printed with that many spaces per level; 0: one line.
  std::string Dump(int indent = 2) const;

 private:
  void DumpTo(std::string* out, int indent, int depth) const;

  Type type_ = Type::kNull;
  bool bool_ = false;
  int64_t integer_ = 0;
  double number_ = 0.0;
  std::string string_;
  std::vector<JsonValue> elements_;
  std::vector<std::pair<std::string, JsonValue>> members_;
};

// `text` as a quoted JSON string literal with escapes.
std::string JsonQuote(const std::string& text);

// Shortest round-trip text of a finite double ("null" otherwise).
std::string JsonNumber(double value);

}  // namespace stereovo
