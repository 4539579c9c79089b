#include "core/eval/evaluation_json.h"

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "core/config/text_parsing.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"

namespace stereovo {

namespace {
constexpr double kDegPer100mPerRadPerM = 180.0 / M_PI * 100.0;

// A number of a segment object; null (how JsonReportText writes NaN) reads as NaN.
double SegmentDouble(const nlohmann::ordered_json& segment, const char* key,
                     const std::string& where) {
  const auto it = segment.find(key);
  if (it == segment.end()) throw InputError(where + "." + key + ": missing");
  if (it->is_null()) return std::numeric_limits<double>::quiet_NaN();
  if (!it->is_number()) throw InputError(where + "." + key + ": expected a number");
  return it->get<double>();
}

int SegmentFrame(const nlohmann::ordered_json& segment, const char* key, const std::string& where) {
  const auto it = segment.find(key);
  if (it == segment.end()) throw InputError(where + "." + key + ": missing");
  if (!it->is_number_integer() || *it < 0 || *it > std::numeric_limits<int>::max()) {
    throw InputError(where + "." + key + ": expected a frame number");
  }
  return it->get<int>();
}
}  // namespace

nlohmann::ordered_json EvaluationToJson(const TrajectoryEvaluation& ev) {
  nlohmann::ordered_json per_length = nlohmann::ordered_json::array();
  for (const KittiLengthError& le : ev.kitti.per_length) {
    per_length.push_back({{"length_m", le.length_m},
                          {"segments", le.segments},
                          {"t_err_pct", le.t_err * 100.0},
                          {"r_err_deg_per_100m", le.r_err * kDegPer100mPerRadPerM}});
  }
  nlohmann::ordered_json out;
  out["frames"] = ev.frames;
  out["path_length_m"] = ev.path_length_m;
  out["segments"] = ev.kitti.segment_count();
  out["t_err_pct"] = ev.kitti.t_err_pct();
  out["r_err_deg_per_100m"] = ev.kitti.r_err_deg_per_100m();
  out["ate_rmse_m"] = ev.ate.rmse_m;
  out["ate_mean_m"] = ev.ate.mean_m;
  out["ate_max_m"] = ev.ate.max_m;
  out["rpe_pairs"] = ev.rpe.pairs;
  out["rpe_trans_rmse_m"] = ev.rpe.trans_rmse_m;
  out["rpe_rot_rmse_deg"] = ev.rpe.rot_rmse_deg;
  out["endpoint_error_m"] = ev.endpoint_error_m;
  out["drift_pct"] = ev.drift_pct;
  out["per_length"] = std::move(per_length);
  out["ate_alignment"] = ToName(ev.ate.alignment);
  out["ate_scale"] = ev.ate.scale;
  out["rpe_1m_pairs"] = ev.rpe_1m.pairs;
  out["rpe_1m_trans_rmse_m"] = ev.rpe_1m.trans_rmse_m;
  out["rpe_1m_rot_rmse_deg"] = ev.rpe_1m.rot_rmse_deg;
  out["rpe_1s_pairs"] = ev.rpe_1s.pairs;
  out["rpe_1s_trans_rmse_m"] = ev.rpe_1s.trans_rmse_m;
  out["rpe_1s_rot_rmse_deg"] = ev.rpe_1s.rot_rmse_deg;
  return out;
}

nlohmann::ordered_json KittiSegmentsToJson(const std::vector<KittiSegmentError>& segments) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const KittiSegmentError& s : segments) {
    out.push_back({{"first_frame", s.first_frame},
                   {"last_frame", s.last_frame},
                   {"length_m", s.length_m},
                   {"t_err", s.t_err},
                   {"r_err", s.r_err}});
  }
  return out;
}

std::vector<KittiSegmentError> KittiSegmentsFromJson(const nlohmann::ordered_json& json) {
  if (!json.is_array()) throw InputError("expected an array of segments");
  std::vector<KittiSegmentError> segments;
  segments.reserve(json.size());
  for (size_t i = 0; i < json.size(); ++i) {
    const nlohmann::ordered_json& item = json[i];
    const std::string where = "[" + std::to_string(i) + "]";
    if (!item.is_object()) throw InputError(where + ": expected an object");
    KittiSegmentError s;
    s.first_frame = SegmentFrame(item, "first_frame", where);
    s.last_frame = SegmentFrame(item, "last_frame", where);
    s.length_m = SegmentDouble(item, "length_m", where);
    s.t_err = SegmentDouble(item, "t_err", where);
    s.r_err = SegmentDouble(item, "r_err", where);
    segments.push_back(s);
  }
  return segments;
}

std::string JsonReportText(const nlohmann::ordered_json& report) {
  // nlohmann writes NaN and infinities as null itself; `replace` keeps dump() from throwing on
  // bytes that are not UTF-8.
  return report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

nlohmann::ordered_json ReadJsonReport(const std::string& path) {
  const std::string text = ReadFileText(path);
  try {
    return nlohmann::ordered_json::parse(text);
  } catch (const nlohmann::ordered_json::parse_error& e) {
    ThrowInputError(path, 0, std::string("not valid JSON: ") + e.what());
  }
}

}  // namespace stereovo
