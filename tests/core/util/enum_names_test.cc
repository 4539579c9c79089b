#include "core/util/enum_names.h"

#include <gtest/gtest.h>

namespace stereovo {
namespace {

enum class Fruit { kApple, kPear };
constexpr std::array<EnumName<Fruit>, 2> EnumNames(Fruit) {
  return {{{Fruit::kApple, "apple"}, {Fruit::kPear, "pear"}}};
}

TEST(EnumNames, NamesAndValuesRoundTrip) {
  EXPECT_STREQ(ToName(Fruit::kApple), "apple");
  EXPECT_STREQ(ToName(Fruit::kPear), "pear");
  EXPECT_STREQ(ToName(static_cast<Fruit>(7)), "?");
  Fruit f = Fruit::kApple;
  EXPECT_TRUE(FromName("pear", &f));
  EXPECT_EQ(f, Fruit::kPear);
  EXPECT_EQ(AllNames<Fruit>(), (std::vector<std::string>{"apple", "pear"}));
}

TEST(EnumNames, OnlyExactWordsParse) {
  Fruit f = Fruit::kPear;
  const std::vector<std::string> bad_words = {"", "Apple", "apple ", "app",
                                              std::string("apple\0x", 7)};
  for (const std::string& bad : bad_words) {
    EXPECT_FALSE(FromName(bad, &f)) << bad;
    EXPECT_EQ(f, Fruit::kPear);  // unchanged
  }
}

}  // namespace
}  // namespace stereovo
