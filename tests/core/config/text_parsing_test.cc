#include "core/config/text_parsing.h"

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace stereovo {
namespace {

int64_t Ns(const std::string& text) {
  int64_t ns = -42;
  EXPECT_TRUE(ParseDecimalSecondsAsNs(text, &ns)) << text;
  return ns;
}

TEST(ParseDecimalSecondsAsNs, ReadsPlainDecimalsExactly) {
  EXPECT_EQ(Ns("1403715273.262142976"), 1403715273262142976);
  EXPECT_EQ(Ns("1403715273.26214"), 1403715273262140000);
  EXPECT_EQ(Ns("0.1"), 100000000);
  EXPECT_EQ(Ns("12"), 12000000000);
  EXPECT_EQ(Ns("12."), 12000000000);
  EXPECT_EQ(Ns(".5"), 500000000);
  EXPECT_EQ(Ns("+3.000000001"), 3000000001);
  EXPECT_EQ(Ns("-0.5"), -500000000);
  EXPECT_EQ(Ns("0.000000000"), 0);
  EXPECT_EQ(Ns("1.1000000000000"), 1100000000);  // zeros beyond the ninth decimal
  EXPECT_EQ(Ns("9223372036.854775807"), std::numeric_limits<int64_t>::max());
}

TEST(ParseDecimalSecondsAsNs, RejectsWhatIsNotAPlainDecimal) {
  int64_t ns = 7;
  for (const char* text :
       {"", ".", "-", "+", "1e9", "1.5e+00", "0x10", "1.2.3", "abc", "1,5", " 1", "1 ", "--1",
        "+-1", "1.0000000001", "9223372036.854775808", "99999999999999999999", "inf", "nan"}) {
    EXPECT_FALSE(ParseDecimalSecondsAsNs(text, &ns)) << "'" << text << "'";
  }
  EXPECT_EQ(ns, 7);  // untouched
}

TEST(ParseNonNegativeInt64, DigitsOnlyWithinRange) {
  int64_t v = 0;
  EXPECT_TRUE(ParseNonNegativeInt64("1403715273262142976", &v));
  EXPECT_EQ(v, 1403715273262142976);
  EXPECT_TRUE(ParseNonNegativeInt64("9223372036854775807", &v));
  EXPECT_EQ(v, std::numeric_limits<int64_t>::max());
  for (const char* text : {"", "9223372036854775808", "-1", "+1", "1.0", "1e3", " 1"}) {
    EXPECT_FALSE(ParseNonNegativeInt64(text, &v)) << text;
  }
}

TEST(SplitCommas, TrimsSpacesAroundFields) {
  EXPECT_EQ(SplitCommas("a, b ,c"), (std::vector<std::string>{"a", "b", "c"}));
  EXPECT_EQ(SplitCommas("1,\t2"), (std::vector<std::string>{"1", "2"}));
  EXPECT_EQ(SplitCommas("x"), (std::vector<std::string>{"x"}));
  EXPECT_EQ(SplitCommas("a,,b,"), (std::vector<std::string>{"a", "", "b", ""}));
}

}  // namespace
}  // namespace stereovo
