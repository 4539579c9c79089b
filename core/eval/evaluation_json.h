#pragma once

#include "core/eval/json_writer.h"
#include "core/eval/trajectory_metrics.h"

namespace stereovo {

// The metrics of one evaluation as a flat JSON object: frames, path_length_m, segments,
// t_err_pct, r_err_deg_per_100m, ate_rmse_m, ate_mean_m, ate_max_m, rpe_pairs, rpe_trans_rmse_m,
// rpe_rot_rmse_deg, endpoint_error_m, drift_pct and per_length (an array of {length_m, segments,
// t_err_pct, r_err_deg_per_100m}). Undefined values (no segments) are null.
JsonValue EvaluationToJson(const TrajectoryEvaluation& evaluation);

}  // namespace stereovo
