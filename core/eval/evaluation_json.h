#pragma once

#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/eval/trajectory_metrics.h"

namespace stereovo {

// The metrics of one evaluation as a flat JSON object: frames, path_length_m, segments,
// t_err_pct, r_err_deg_per_100m, ate_rmse_m, ate_mean_m, ate_max_m, rpe_pairs, rpe_trans_rmse_m,
// rpe_rot_rmse_deg, endpoint_error_m, drift_pct, per_length (an array of {length_m, segments,
// t_err_pct, r_err_deg_per_100m}), then ate_alignment ("se3", "sim3" or "none"), ate_scale,
// and the RPE over 1 m of ground-truth path and over 1 s: rpe_1m_pairs, rpe_1m_trans_rmse_m,
// rpe_1m_rot_rmse_deg, rpe_1s_pairs, rpe_1s_trans_rmse_m, rpe_1s_rot_rmse_deg. Keys keep this
// order. Undefined values (no segments, no pairs, no timestamps) are NaN in the object and null
// in the text of JsonReportText.
nlohmann::ordered_json EvaluationToJson(const TrajectoryEvaluation& evaluation);

// The devkit segments of a KITTI evaluation (KittiMetricResult::segments, what pooling over
// sequences needs) as an array of {first_frame, last_frame, length_m, t_err, r_err}, in order.
// Written by JsonReportText and read back by KittiSegmentsFromJson the doubles are bit-identical;
// a non-finite value is written as null and reads back as NaN.
nlohmann::ordered_json KittiSegmentsToJson(const std::vector<KittiSegmentError>& segments);

// The inverse of KittiSegmentsToJson. Throws InputError naming the element and key ("[3].t_err:
// expected a number") when `json` is not such an array; callers put the file name in front.
std::vector<KittiSegmentError> KittiSegmentsFromJson(const nlohmann::ordered_json& json);

// The text of a report file: 2-space indentation, a final newline, non-finite numbers as null,
// doubles in the shortest form that reads back to the same value, and bytes that are not UTF-8
// (a file name in another encoding) replaced by U+FFFD, so the file is always valid JSON.
std::string JsonReportText(const nlohmann::ordered_json& report);

// The JSON document in file `path`, keys in file order. Throws InputError naming the file when
// it cannot be read or is not valid JSON.
nlohmann::ordered_json ReadJsonReport(const std::string& path);

}  // namespace stereovo
