#include "core/eval/evaluation_json.h"

#include <cmath>

namespace stereovo {

namespace {
constexpr double kDegPer100mPerRadPerM = 180.0 / M_PI * 100.0;
}  // namespace

JsonValue EvaluationToJson(const TrajectoryEvaluation& ev) {
  JsonValue per_length = JsonValue::Array();
  for (const KittiLengthError& le : ev.kitti.per_length) {
    JsonValue item = JsonValue::Object();
    item.Set("length_m", le.length_m);
    item.Set("segments", le.segments);
    item.Set("t_err_pct", le.t_err * 100.0);
    item.Set("r_err_deg_per_100m", le.r_err * kDegPer100mPerRadPerM);
    per_length.Append(std::move(item));
  }
  JsonValue out = JsonValue::Object();
  out.Set("frames", ev.frames);
  out.Set("path_length_m", ev.path_length_m);
  out.Set("segments", ev.kitti.segment_count());
  out.Set("t_err_pct", ev.kitti.t_err_pct());
  out.Set("r_err_deg_per_100m", ev.kitti.r_err_deg_per_100m());
  out.Set("ate_rmse_m", ev.ate.rmse_m);
  out.Set("ate_mean_m", ev.ate.mean_m);
  out.Set("ate_max_m", ev.ate.max_m);
  out.Set("rpe_pairs", ev.rpe.pairs);
  out.Set("rpe_trans_rmse_m", ev.rpe.trans_rmse_m);
  out.Set("rpe_rot_rmse_deg", ev.rpe.rot_rmse_deg);
  out.Set("endpoint_error_m", ev.endpoint_error_m);
  out.Set("drift_pct", ev.drift_pct);
  out.Set("per_length", std::move(per_length));
  return out;
}

}  // namespace stereovo
