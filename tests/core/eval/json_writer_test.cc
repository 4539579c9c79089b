#include "core/eval/json_writer.h"

#include <cstdlib>
#include <limits>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

TEST(JsonWriter, ScalarsAndNonFiniteNumbers) {
  EXPECT_EQ(JsonValue().Dump(0), "null");
  EXPECT_EQ(JsonValue(true).Dump(0), "true");
  EXPECT_EQ(JsonValue(false).Dump(0), "false");
  EXPECT_EQ(JsonValue(42).Dump(0), "42");
  EXPECT_EQ(JsonValue(size_t{7}).Dump(0), "7");
  EXPECT_EQ(JsonValue(int64_t{-9000000000}).Dump(0), "-9000000000");
  EXPECT_EQ(JsonValue(0.1).Dump(0), "0.1");
  EXPECT_EQ(JsonValue(-0.0).Dump(0), "0");
  EXPECT_EQ(JsonValue(std::numeric_limits<double>::quiet_NaN()).Dump(0), "null");
  EXPECT_EQ(JsonValue(std::numeric_limits<double>::infinity()).Dump(0), "null");
  EXPECT_EQ(JsonValue(-std::numeric_limits<double>::infinity()).Dump(0), "null");
}

TEST(JsonWriter, NumbersRoundTrip) {
  for (const double v : {1.0 / 3.0, 1e-300, 6.02214076e23, -2.5e-7, 3724.1931234567891}) {
    const std::string text = JsonNumber(v);
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
  }
}

TEST(JsonWriter, EscapesStrings) {
  EXPECT_EQ(JsonQuote("plain"), "\"plain\"");
  EXPECT_EQ(JsonQuote("a\"b\\c"), "\"a\\\"b\\\\c\"");
  EXPECT_EQ(JsonQuote("l1\nl2\tx\r"), "\"l1\\nl2\\tx\\r\"");
  EXPECT_EQ(JsonQuote(std::string("\x01\x1f", 2)), "\"\\u0001\\u001f\"");
  EXPECT_EQ(JsonQuote("caf\xc3\xa9"), "\"caf\xc3\xa9\"");  // UTF-8 unchanged
  EXPECT_EQ(JsonValue("path/with \"quotes\"").Dump(0), "\"path/with \\\"quotes\\\"\"");
}

TEST(JsonWriter, NestedObjectsAndArrays) {
  JsonValue inner = JsonValue::Object();
  inner.Set("length_m", 100.0).Set("t_err_pct", std::numeric_limits<double>::quiet_NaN());
  JsonValue list = JsonValue::Array();
  list.Append(inner).Append(JsonValue::Object());
  JsonValue root = JsonValue::Object();
  root.Set("name", "seq \"00\"");
  root.Set("per_length", list);
  root.Set("lengths", JsonValue::ArrayOf(std::vector<double>{100, 200.5}));
  root.Set("empty", JsonValue::Array());
  EXPECT_EQ(root.Dump(0),
            "{\"name\":\"seq \\\"00\\\"\",\"per_length\":[{\"length_m\":100,\"t_err_pct\":null},"
            "{}],\"lengths\":[100,200.5],\"empty\":[]}");
  EXPECT_EQ(root.Dump(2),
            "{\n"
            "  \"name\": \"seq \\\"00\\\"\",\n"
            "  \"per_length\": [\n"
            "    {\n"
            "      \"length_m\": 100,\n"
            "      \"t_err_pct\": null\n"
            "    },\n"
            "    {}\n"
            "  ],\n"
            "  \"lengths\": [100, 200.5],\n"
            "  \"empty\": []\n"
            "}\n");
}

TEST(JsonWriter, SetReplacesInPlaceAndFinds) {
  JsonValue o;  // null becomes an object on Set
  o.Set("a", 1).Set("b", 2).Set("a", "one");
  EXPECT_EQ(o.Dump(0), "{\"a\":\"one\",\"b\":2}");
  ASSERT_NE(o.Find("b"), nullptr);
  EXPECT_EQ(o.Find("b")->type(), JsonValue::Type::kInteger);
  EXPECT_EQ(o.Find("missing"), nullptr);
  EXPECT_THROW(o.Append(3), std::logic_error);
}

}  // namespace
}  // namespace stereovo
