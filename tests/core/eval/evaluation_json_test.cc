#include "core/eval/evaluation_json.h"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/eval/trajectory_metrics.h"
#include "test_support.h"

namespace stereovo {
namespace {

using nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

// A straight drive of `frames` poses, 1 m apart, and a copy stretched by `scale`.
std::vector<Pose> Straight(int frames, double scale) {
  std::vector<Pose> poses;
  for (int i = 0; i < frames; ++i) {
    Pose T = Pose::Identity();
    T.translation() = Eigen::Vector3d(0.0, 0.0, scale * i);
    poses.push_back(T);
  }
  return poses;
}

TEST(EvaluationJson, KeysInDocumentedOrderWithTheMetrics) {
  EvaluationOptions options;
  options.kitti.lengths_m = {10, 20};
  const TrajectoryEvaluation ev =
      EvaluateTrajectory(Straight(60, 1.0), Straight(60, 1.01), options);
  ASSERT_GT(ev.kitti.segment_count(), 0);
  ordered_json j = EvaluationToJson(ev);
  EXPECT_EQ(test::JsonKeys(j),
            (std::vector<std::string>{"frames", "path_length_m", "segments", "t_err_pct",
                                      "r_err_deg_per_100m", "ate_rmse_m", "ate_mean_m", "ate_max_m",
                                      "rpe_pairs", "rpe_trans_rmse_m", "rpe_rot_rmse_deg",
                                      "endpoint_error_m", "drift_pct", "per_length"}));
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["segments"], ev.kitti.segment_count());
  EXPECT_EQ(j["t_err_pct"].get<double>(), ev.kitti.t_err_pct());
  EXPECT_EQ(j["r_err_deg_per_100m"].get<double>(), ev.kitti.r_err_deg_per_100m());
  EXPECT_EQ(j["ate_rmse_m"].get<double>(), ev.ate.rmse_m);
  EXPECT_EQ(j["rpe_pairs"], 59);
  EXPECT_EQ(j["drift_pct"].get<double>(), ev.drift_pct);
  ASSERT_EQ(j["per_length"].size(), 2u);
  ordered_json first = j["per_length"][0];
  EXPECT_EQ(test::JsonKeys(first),
            (std::vector<std::string>{"length_m", "segments", "t_err_pct", "r_err_deg_per_100m"}));
  EXPECT_EQ(first["length_m"].get<double>(), 10.0);
  EXPECT_EQ(first["segments"], ev.kitti.per_length[0].segments);
  EXPECT_EQ(first["t_err_pct"].get<double>(), ev.kitti.per_length[0].t_err * 100.0);
  EXPECT_GT(first["t_err_pct"].get<double>(), 0.5);  // the estimate is stretched by 1 %
}

TEST(EvaluationJson, UndefinedMetricsAreNullInTheText) {
  EvaluationOptions options;
  options.kitti.lengths_m = {100};  // longer than the 19 m drive: no segments
  const TrajectoryEvaluation ev = EvaluateTrajectory(Straight(20, 1.0), Straight(20, 1.0), options);
  ASSERT_EQ(ev.kitti.segment_count(), 0);
  ordered_json back = ordered_json::parse(JsonReportText(EvaluationToJson(ev)));
  EXPECT_EQ(back["segments"], 0);
  EXPECT_TRUE(back["t_err_pct"].is_null());
  EXPECT_TRUE(back["r_err_deg_per_100m"].is_null());
  EXPECT_TRUE(back["per_length"][0]["t_err_pct"].is_null());
  EXPECT_TRUE(back["ate_rmse_m"].is_number());
}

TEST(JsonReportText, NonFiniteNumbersAreNull) {
  const ordered_json j = {
      {"nan", kNaN}, {"inf", kInf}, {"minus_inf", -kInf}, {"list", {1.5, kNaN}}};
  const std::string text = JsonReportText(j);
  EXPECT_EQ(text,
            "{\n"
            "  \"nan\": null,\n"
            "  \"inf\": null,\n"
            "  \"minus_inf\": null,\n"
            "  \"list\": [\n"
            "    1.5,\n"
            "    null\n"
            "  ]\n"
            "}\n");
  EXPECT_NO_THROW(ordered_json::parse(text));
}

TEST(JsonReportText, DoublesReadBackExactly) {
  for (const double v : {1.0 / 3.0, 1e-300, 6.02214076e23, -2.5e-7, 3724.1931234567891, 0.000812,
                         7.412194749999999, 10.0}) {
    const std::string text = ordered_json(v).dump();
    EXPECT_EQ(std::strtod(text.c_str(), nullptr), v) << text;
    EXPECT_EQ(ordered_json::parse(JsonReportText({{"v", v}}))["v"].get<double>(), v) << text;
  }
  // Integers stay integers; doubles with an integral value keep a decimal point.
  EXPECT_EQ(ordered_json(42).dump(), "42");
  EXPECT_EQ(ordered_json(int64_t{-9000000000}).dump(), "-9000000000");
  EXPECT_EQ(ordered_json(10.0).dump(), "10.0");
}

TEST(JsonReportText, StringsAreEscapedAndAlwaysValidUtf8) {
  const ordered_json j = {{"quotes", "a\"b\\c"},
                          {"controls", "l1\nl2\tx\x01"},
                          {"utf8", "caf\xc3\xa9"},
                          {"latin1", "caf\xe9.txt"}};
  const std::string text = JsonReportText(j);
  EXPECT_NE(text.find(R"("quotes": "a\"b\\c")"), std::string::npos) << text;
  EXPECT_NE(text.find(R"("controls": "l1\nl2\tx\u0001")"), std::string::npos) << text;
  EXPECT_NE(text.find("\"utf8\": \"caf\xc3\xa9\""), std::string::npos) << text;  // unchanged
  // A byte that is not UTF-8 becomes U+FFFD instead of an exception or invalid JSON.
  EXPECT_NE(text.find("\"latin1\": \"caf\xef\xbf\xbd.txt\""), std::string::npos) << text;
  ordered_json back = ordered_json::parse(text);
  EXPECT_EQ(back["quotes"], "a\"b\\c");
  EXPECT_EQ(back["controls"], "l1\nl2\tx\x01");
}

}  // namespace
}  // namespace stereovo
