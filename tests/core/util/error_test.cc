#include "core/util/error.h"

#include <gtest/gtest.h>

namespace stereovo {
namespace {

TEST(OptionError, NamesItsFieldsByAddressAndReplacesEveryOtherMarker) {
  struct {
    double low = 1.0;
    double high = 0.5;
  } o;
  try {
    ThrowOptionError(&o.high, "must exceed {other} ({other} is 1)", &o.low);
    FAIL() << "no OptionError";
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), &o.high);
    EXPECT_EQ(e.other(), &o.low);
    EXPECT_EQ(e.Message("x.low"), "must exceed x.low (x.low is 1)");
    EXPECT_STREQ(e.what(), "must exceed another option (another option is 1)");
  }
}

TEST(OptionError, IsAnInputErrorSoTheCommandLineExitsWithStatus2) {
  int field = 0;
  EXPECT_THROW(ThrowOptionError(&field, "must be positive"), InputError);
  try {
    ThrowOptionError(&field, "must be positive");
  } catch (const OptionError& e) {
    EXPECT_EQ(e.other(), nullptr);
    EXPECT_EQ(e.Message("unused"), "must be positive");
  }
}

}  // namespace
}  // namespace stereovo
