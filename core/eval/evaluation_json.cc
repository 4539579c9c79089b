#include "core/eval/evaluation_json.h"

#include <cmath>

namespace stereovo {

namespace {
constexpr double kDegPer100mPerRadPerM = 180.0 / M_PI * 100.0;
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
  return out;
}

std::string JsonReportText(const nlohmann::ordered_json& report) {
  // nlohmann writes NaN and infinities as null itself; `replace` keeps dump() from throwing on
  // bytes that are not UTF-8.
  return report.dump(2, ' ', false, nlohmann::ordered_json::error_handler_t::replace) + "\n";
}

}  // namespace stereovo
