#include "apps/benchmark_results.h"

#include <cstdarg>
#include <cstdio>
#include <limits>

#include "core/eval/evaluation_json.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

using Json = nlohmann::ordered_json;

// The keys of an evaluation the table shows; each a number, or null for an undefined value.
constexpr const char* kRowKeys[] = {
    "frames", "path_length_m", "t_err_pct", "r_err_deg_per_100m", "ate_rmse_m", "drift_pct"};

void AppendFormat(std::string* out, const char* format, ...) __attribute__((format(printf, 2, 3)));
void AppendFormat(std::string* out, const char* format, ...) {
  va_list args;
  va_start(args, format);
  va_list again;
  va_copy(again, args);
  const int size = std::vsnprintf(nullptr, 0, format, args);
  va_end(args);
  if (size > 0) {
    std::string text(static_cast<size_t>(size) + 1, '\0');
    std::vsnprintf(text.data(), text.size(), format, again);
    text.pop_back();
    *out += text;
  }
  va_end(again);
}

// Null (how JsonReportText writes NaN) reads as NaN.
double NumberOrNaN(const Json& value) {
  return value.is_null() ? std::numeric_limits<double>::quiet_NaN() : value.get<double>();
}

const Json& Member(const Json& object, const char* key, const std::string& path) {
  const auto it = object.find(key);
  if (it == object.end()) ThrowInputError(path, 0, std::string("key '") + key + "' missing");
  return *it;
}

[[noreturn]] void BadKey(const std::string& path, const char* key, const char* expected) {
  ThrowInputError(path, 0, std::string("key '") + key + "': expected " + expected);
}

int IntMember(const Json& object, const char* key, const std::string& path) {
  const Json& v = Member(object, key, path);
  if (!v.is_number_integer() || v < std::numeric_limits<int>::min() ||
      v > std::numeric_limits<int>::max()) {
    BadKey(path, key, "an integer");
  }
  return v.get<int>();
}

std::string StringMember(const Json& object, const char* key, const std::string& path) {
  const Json& v = Member(object, key, path);
  if (!v.is_string()) BadKey(path, key, "a string");
  return v.get<std::string>();
}

std::vector<std::string> StringsMember(const Json& object, const char* key,
                                       const std::string& path) {
  const Json& v = Member(object, key, path);
  std::vector<std::string> out;
  if (!v.is_array()) BadKey(path, key, "an array of strings");
  for (const Json& item : v) {
    if (!item.is_string()) BadKey(path, key, "an array of strings");
    out.push_back(item.get<std::string>());
  }
  return out;
}

}  // namespace

std::string TrajectoryFile(const std::string& dir, const std::string& sequence) {
  return dir + "/" + sequence + ".txt";
}
std::string RunReportFile(const std::string& dir, const std::string& sequence) {
  return dir + "/" + sequence + ".json";
}
std::string ResultFile(const std::string& dir, const std::string& sequence) {
  return dir + "/" + sequence + ".result.json";
}
std::string ManifestFile(const std::string& dir) { return dir + "/shard.json"; }
std::string BenchmarkReportFile(const std::string& dir) { return dir + "/benchmark.json"; }

Json SequenceResultToJson(const std::string& sequence, int exit_status, bool has_ground_truth,
                          const TrajectoryEvaluation* evaluation) {
  Json out;
  out["sequence"] = sequence;
  out["exit_status"] = exit_status;
  out["ground_truth"] = has_ground_truth;
  out["evaluation"] = evaluation ? EvaluationToJson(*evaluation) : Json();
  out["kitti_segments"] =
      evaluation ? KittiSegmentsToJson(evaluation->kitti.segments) : Json::array();
  return out;
}

SequenceResult ReadSequenceResult(const std::string& path, const std::string& sequence) {
  const Json j = ReadJsonReport(path);
  if (!j.is_object()) ThrowInputError(path, 0, "expected a JSON object");
  SequenceResult r;
  r.sequence = StringMember(j, "sequence", path);
  if (r.sequence != sequence) {
    ThrowInputError(path, 0, "holds sequence '" + r.sequence + "', expected '" + sequence + "'");
  }
  r.exit_status = IntMember(j, "exit_status", path);
  const Json& gt = Member(j, "ground_truth", path);
  if (!gt.is_boolean()) BadKey(path, "ground_truth", "true or false");
  r.has_ground_truth = gt.get<bool>();
  r.evaluation = Member(j, "evaluation", path);
  if (r.exit_status == 0 && r.has_ground_truth) {
    if (!r.evaluation.is_object()) BadKey(path, "evaluation", "an object");
    for (const char* key : kRowKeys) {
      const Json& v = Member(r.evaluation, key, path);
      if (!v.is_number() && !v.is_null()) {
        ThrowInputError(path, 0, std::string("key 'evaluation.") + key + "': expected a number");
      }
    }
    if (!r.evaluation["frames"].is_number_integer()) {
      BadKey(path, "evaluation.frames", "an integer");
    }
  } else if (!r.evaluation.is_null()) {
    BadKey(path, "evaluation", "null for a failed run or one without ground truth");
  }
  try {
    r.segments = KittiSegmentsFromJson(Member(j, "kitti_segments", path));
  } catch (const InputError& e) {
    ThrowInputError(path, 0, std::string("key 'kitti_segments': ") + e.what());
  }
  return r;
}

Json ShardManifestToJson(const ShardManifest& m) {
  Json out;
  out["shard"] = m.shard.index;
  out["shards"] = m.shard.count;
  out["mode"] = m.mode;
  out["sequences"] = m.sequences;
  out["lengths_m"] = m.lengths_m;
  out["ran"] = m.ran;
  return out;
}

ShardManifest ReadShardManifest(const std::string& dir) {
  const std::string path = ManifestFile(dir);
  const Json j = ReadJsonReport(path);
  if (!j.is_object()) ThrowInputError(path, 0, "expected a JSON object");
  ShardManifest m;
  m.shard.index = IntMember(j, "shard", path);
  m.shard.count = IntMember(j, "shards", path);
  if (m.shard.count < 1 || m.shard.index < 1 || m.shard.index > m.shard.count) {
    ThrowInputError(path, 0,
                    "shard " + std::to_string(m.shard.index) + " of " +
                        std::to_string(m.shard.count) + " is not 1 <= K <= N");
  }
  m.mode = StringMember(j, "mode", path);
  m.sequences = StringsMember(j, "sequences", path);
  const Json& lengths = Member(j, "lengths_m", path);
  if (!lengths.is_array()) BadKey(path, "lengths_m", "an array of numbers");
  for (const Json& v : lengths) {
    if (!v.is_number()) BadKey(path, "lengths_m", "an array of numbers");
    m.lengths_m.push_back(v.get<double>());
  }
  m.ran = StringsMember(j, "ran", path);
  return m;
}

BenchmarkSummary SummarizeBenchmark(const std::vector<SequenceResult>& results,
                                    const std::string& mode, const KittiMetricOptions& kitti,
                                    const std::string& out_dir, const std::string& pooled_label) {
  BenchmarkSummary s;
  AppendFormat(&s.table, "%-6s %7s %10s %9s %12s %9s %9s\n", "seq", "frames", "length m", "t_err %",
               "r_err", "ATE m", "drift %");
  std::vector<KittiMetricResult> evaluated;
  Json per_sequence = Json::array();
  for (const SequenceResult& r : results) {
    const char* name = r.sequence.c_str();
    if (r.exit_status != 0) {
      AppendFormat(&s.table, "%-6s failed (exit status %d)\n", name, r.exit_status);
      s.all_ok = false;
      continue;
    }
    if (!r.has_ground_truth) {
      AppendFormat(&s.table, "%-6s %s written (no ground truth)\n", name,
                   TrajectoryFile(out_dir, r.sequence).c_str());
      continue;
    }
    const Json& e = r.evaluation;
    AppendFormat(&s.table, "%-6s %7d %10.1f %9.3f %12.4f %9.3f %9.3f\n", name,
                 e["frames"].get<int>(), NumberOrNaN(e["path_length_m"]),
                 NumberOrNaN(e["t_err_pct"]), NumberOrNaN(e["r_err_deg_per_100m"]),
                 NumberOrNaN(e["ate_rmse_m"]), NumberOrNaN(e["drift_pct"]));
    Json entry = e;
    entry["sequence"] = r.sequence;
    per_sequence.push_back(std::move(entry));
    KittiMetricResult k;
    k.segments = r.segments;
    evaluated.push_back(std::move(k));
  }
  s.report = {{"mode", mode}, {"sequences", std::move(per_sequence)}};
  if (!evaluated.empty()) {
    const KittiMetricResult pooled = PoolKittiResults(evaluated, kitti);
    AppendFormat(&s.table, "%-6s %7s %10s %9.3f %12.4f   (%d segments pooled)\n",
                 pooled_label.c_str(), "", "", pooled.t_err_pct(), pooled.r_err_deg_per_100m(),
                 pooled.segment_count());
    s.report["t_err_pct"] = pooled.t_err_pct();
    s.report["r_err_deg_per_100m"] = pooled.r_err_deg_per_100m();
    s.report["segments"] = pooled.segment_count();
  }
  AppendFormat(&s.table, "(r_err in deg/100 m)\n");
  return s;
}

}  // namespace stereovo
