#include "frontend/diagnostics/row_offset.h"

#include <string>

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

#include "core/util/error.h"

namespace stereovo {
namespace {

std::string ValidationError(const RowOffsetOptions& o) {
  try {
    o.Validate();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RowOffsetOptions, ValidateRejectsEachBadField) {
  EXPECT_EQ(ValidationError(RowOffsetOptions()), "");
  RowOffsetOptions o;
  o.max_points_per_frame = 0;
  EXPECT_EQ(ValidationError(o), "row offsets: max_points_per_frame must be >= 1");
  o = RowOffsetOptions();
  o.window_px = 20;
  EXPECT_EQ(ValidationError(o), "row offsets: window_px must be odd and at least 5");
  o.window_px = 3;
  EXPECT_EQ(ValidationError(o), "row offsets: window_px must be odd and at least 5");
  o = RowOffsetOptions();
  o.max_disagreement_px = 0.0;
  EXPECT_EQ(ValidationError(o), "row offsets: max_disagreement_px must be positive");
}

// The measurement validates its options before it looks at the matches, also when there are
// none to measure.
TEST(MeasureRowOffsets, ValidatesItsOptions) {
  const cv::Mat image(48, 64, CV_8U, cv::Scalar(128));
  const StereoFeatures none;
  EXPECT_TRUE(MeasureRowOffsets(image, image, none, 0.0).empty());
  RowOffsetOptions o;
  o.window_px = 4;
  EXPECT_THROW(MeasureRowOffsets(image, image, none, 0.0, o), InputError);
}

}  // namespace
}  // namespace stereovo
