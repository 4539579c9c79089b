#include "core/eval/evaluation_json.h"

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/eval/trajectory_metrics.h"
#include "core/util/error.h"
#include "test_support.h"

namespace stereovo {
namespace {

using nlohmann::ordered_json;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(EvaluationJson, KeysInDocumentedOrderWithTheMetrics) {
  EvaluationOptions options;
  options.kitti.lengths_m = {10, 20};
  const TrajectoryEvaluation ev =
      EvaluateTrajectory(test::StraightDrive(60, 1.0), test::StraightDrive(60, 1.01), options);
  ASSERT_GT(ev.kitti.segment_count(), 0);
  ordered_json j = EvaluationToJson(ev);
  EXPECT_EQ(test::JsonKeys(j), (std::vector<std::string>{"frames",
                                                         "path_length_m",
                                                         "segments",
                                                         "t_err_pct",
                                                         "r_err_deg_per_100m",
                                                         "ate_rmse_m",
                                                         "ate_mean_m",
                                                         "ate_max_m",
                                                         "rpe_pairs",
                                                         "rpe_trans_rmse_m",
                                                         "rpe_rot_rmse_deg",
                                                         "endpoint_error_m",
                                                         "drift_pct",
                                                         "per_length",
                                                         "ate_alignment",
                                                         "ate_scale",
                                                         "rpe_1m_pairs",
                                                         "rpe_1m_trans_rmse_m",
                                                         "rpe_1m_rot_rmse_deg",
                                                         "rpe_1s_pairs",
                                                         "rpe_1s_trans_rmse_m",
                                                         "rpe_1s_rot_rmse_deg"}));
  EXPECT_EQ(j["frames"], 60);
  EXPECT_EQ(j["segments"], ev.kitti.segment_count());
  EXPECT_EQ(j["t_err_pct"].get<double>(), ev.kitti.t_err_pct());
  EXPECT_EQ(j["r_err_deg_per_100m"].get<double>(), ev.kitti.r_err_deg_per_100m());
  EXPECT_EQ(j["ate_rmse_m"].get<double>(), ev.ate.rmse_m);
  EXPECT_EQ(j["rpe_pairs"], 59);
  EXPECT_EQ(j["drift_pct"].get<double>(), ev.drift_pct);
  EXPECT_EQ(j["ate_alignment"], "se3");
  EXPECT_EQ(j["ate_scale"].get<double>(), 1.0);
  EXPECT_EQ(j["rpe_1m_pairs"], 59);  // the poses are 1 m apart
  EXPECT_EQ(j["rpe_1m_trans_rmse_m"].get<double>(), ev.rpe_1m.trans_rmse_m);
  EXPECT_EQ(j["rpe_1s_pairs"], 0);  // no timestamps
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
  const TrajectoryEvaluation ev =
      EvaluateTrajectory(test::StraightDrive(20, 1.0), test::StraightDrive(20, 1.0), options);
  ASSERT_EQ(ev.kitti.segment_count(), 0);
  ordered_json back = ordered_json::parse(JsonReportText(EvaluationToJson(ev)));
  EXPECT_EQ(back["segments"], 0);
  EXPECT_TRUE(back["t_err_pct"].is_null());
  EXPECT_TRUE(back["r_err_deg_per_100m"].is_null());
  EXPECT_TRUE(back["per_length"][0]["t_err_pct"].is_null());
  EXPECT_TRUE(back["ate_rmse_m"].is_number());
  // Without timestamps there is no 1-second RPE.
  EXPECT_EQ(back["rpe_1s_pairs"], 0);
  EXPECT_TRUE(back["rpe_1s_trans_rmse_m"].is_null());
  EXPECT_TRUE(back["rpe_1s_rot_rmse_deg"].is_null());
}

TEST(KittiSegmentsJson, RoundTripIsBitIdenticalAndNullIsNaN) {
  EvaluationOptions options;
  options.kitti.lengths_m = {10, 20};
  const TrajectoryEvaluation ev =
      EvaluateTrajectory(test::StraightDrive(60, 1.0), test::StraightDrive(60, 1.0137), options);
  std::vector<KittiSegmentError> segments = ev.kitti.segments;
  ASSERT_GT(segments.size(), 3u);
  // Values whose shortest decimal form is long, tiny or huge, and the non-finite ones.
  segments[0].t_err = 1.0 / 3.0;
  segments[0].r_err = 4.9406564584124654e-324;  // the smallest subnormal
  segments[1].length_m = 1.7976931348623157e308;
  segments[1].t_err = kNaN;
  segments[2].r_err = kInf;  // written as null too: reads back as NaN
  segments[2].first_frame = 2147483647;

  const std::string text = JsonReportText(KittiSegmentsToJson(segments));
  const std::vector<KittiSegmentError> back = KittiSegmentsFromJson(ordered_json::parse(text));
  ASSERT_EQ(back.size(), segments.size());
  auto same_bits = [](double a, double b) {
    return std::memcmp(&a, &b, sizeof(double)) == 0 || (std::isnan(a) && std::isnan(b));
  };
  for (size_t i = 0; i < segments.size(); ++i) {
    const KittiSegmentError& a = segments[i];
    const KittiSegmentError& b = back[i];
    EXPECT_EQ(a.first_frame, b.first_frame) << i;
    EXPECT_EQ(a.last_frame, b.last_frame) << i;
    EXPECT_TRUE(same_bits(a.length_m, b.length_m)) << i;
    EXPECT_TRUE(same_bits(a.t_err, b.t_err)) << i;
    if (std::isfinite(a.r_err)) {
      EXPECT_TRUE(same_bits(a.r_err, b.r_err)) << i;
    }
  }
  EXPECT_TRUE(std::isnan(back[1].t_err));
  EXPECT_TRUE(std::isnan(back[2].r_err));
  // The finite doubles are bit-identical, not only equal.
  EXPECT_EQ(std::memcmp(&back[0].r_err, &segments[0].r_err, sizeof(double)), 0);
  EXPECT_EQ(JsonReportText(KittiSegmentsToJson(back)), text);  // the text is stable too
  EXPECT_EQ(test::JsonKeys(ordered_json::parse(text)[0]),
            (std::vector<std::string>{"first_frame", "last_frame", "length_m", "t_err", "r_err"}));
  // Pooling what was read back gives the pooled numbers of the original segments.
  KittiMetricResult original;
  original.segments = ev.kitti.segments;
  KittiMetricResult read;
  read.segments = KittiSegmentsFromJson(
      ordered_json::parse(JsonReportText(KittiSegmentsToJson(ev.kitti.segments))));
  const KittiMetricResult a = PoolKittiResults({original, original}, options.kitti);
  const KittiMetricResult b = PoolKittiResults({read, read}, options.kitti);
  EXPECT_EQ(std::memcmp(&a.t_err, &b.t_err, sizeof(double)), 0);
  EXPECT_EQ(std::memcmp(&a.r_err, &b.r_err, sizeof(double)), 0);
  EXPECT_TRUE(KittiSegmentsFromJson(ordered_json::array()).empty());
}

TEST(KittiSegmentsJson, MalformedInputNamesTheElementAndKey) {
  auto message = [](const std::string& text) {
    try {
      KittiSegmentsFromJson(ordered_json::parse(text));
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string good = R"({"first_frame": 0, "last_frame": 9, "length_m": 10.0, )"
                           R"("t_err": 0.01, "r_err": 0.001})";
  EXPECT_EQ(message("{}"), "expected an array of segments");
  EXPECT_EQ(message("[1]"), "[0]: expected an object");
  EXPECT_EQ(message("[" + good +
                    R"(, {"first_frame": 0, "last_frame": 9, "length_m": 10.0, )"
                    R"("t_err": "x", "r_err": 0.001}])"),
            "[1].t_err: expected a number");
  EXPECT_EQ(message(R"([{"first_frame": 0, "length_m": 10.0, "t_err": 0.01, "r_err": 0.001}])"),
            "[0].last_frame: missing");
  EXPECT_EQ(message(R"([{"first_frame": 1.5, "last_frame": 9, "length_m": 10.0, )"
                    R"("t_err": 0.01, "r_err": 0.001}])"),
            "[0].first_frame: expected a frame number");
  EXPECT_EQ(message(R"([{"first_frame": -1, "last_frame": 9, "length_m": 10.0, )"
                    R"("t_err": 0.01, "r_err": 0.001}])"),
            "[0].first_frame: expected a frame number");
}

TEST(ReadJsonReport, ReadsAFileAndNamesABadOne) {
  test::TempDir dir;
  auto write = [](const std::string& path, const std::string& text) {
    std::ofstream(path, std::ios::binary) << text;
  };
  const ordered_json j = {{"b", 1}, {"a", kNaN}};
  write(dir / "ok.json", JsonReportText(j));
  const ordered_json back = ReadJsonReport(dir / "ok.json");
  EXPECT_EQ(test::JsonKeys(back), (std::vector<std::string>{"b", "a"}));
  EXPECT_TRUE(back["a"].is_null());
  write(dir / "bad.json", "{\"a\": ");
  EXPECT_THROW(ReadJsonReport(dir / "bad.json"), InputError);
  try {
    ReadJsonReport(dir / "bad.json");
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "bad.json"), std::string::npos) << e.what();
  }
  try {
    ReadJsonReport(dir / "missing.json");
    ADD_FAILURE() << "no error for a missing file";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(dir / "missing.json"), std::string::npos) << e.what();
  }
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
