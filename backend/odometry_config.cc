#include "backend/odometry_config.h"

#include <algorithm>
#include <cstdint>
#include <sstream>

#include "core/config/config_reader.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"

namespace stereovo {
namespace {

// The key table, one binder per section: key(name, &field) for every configuration key, in
// reading order. `Options` is OdometryOptions or const OdometryOptions (a walk that only looks
// at the fields' addresses), and so are the sections.

template <typename Options, typename Key>
void BindOdometryModeKeys(Options* o, Key& key) {
  key("odometry.mode", &o->mode);
  key("odometry.seed", &o->seed);
  key("odometry.refine", &o->refine);
}

template <typename Features, typename Key>
void BindFeatureKeys(Features& f, Key& key) {
  key("features.type", &f.type);
  key("features.max_features", &f.max_features);
  key("features.scale_factor", &f.scale_factor);
  key("features.levels", &f.levels);
  key("features.pyramid", &f.pyramid);
  key("features.fast_threshold", &f.fast_threshold);
  key("features.min_fast_threshold", &f.min_fast_threshold);
  key("features.grid_cols", &f.grid_cols);
  key("features.grid_rows", &f.grid_rows);
  key("features.border_px", &f.border_px);
  key("features.overlap_margin_px", &f.overlap_margin_px);
  key("features.row_begin", &f.row_begin);
  key("features.row_end", &f.row_end);
}

template <typename Stereo, typename Key>
void BindStereoKeys(Stereo& s, Key& key) {
  key("stereo.method", &s.method);
  key("stereo.row_tolerance_px", &s.row_tolerance_px);
  key("stereo.min_disparity_px", &s.min_disparity_px);
  key("stereo.max_disparity_px", &s.max_disparity_px);
  key("stereo.max_descriptor_distance", &s.max_descriptor_distance);
  key("stereo.max_descriptor_distance_l2", &s.max_descriptor_distance_l2);
  key("stereo.ratio", &s.ratio);
  key("stereo.subpixel", &s.subpixel);
  key("stereo.subpixel_method", &s.subpixel_method);
  key("stereo.patch_radius", &s.patch_radius);
  key("stereo.max_depth_baselines", &s.max_depth_baselines);
  key("stereo.dense_block_size", &s.dense_block_size);
}

template <typename Association, typename Key>
void BindAssociationKeys(Association& a, Key& key) {
  key("association.consistency", &a.consistency);
  key("association.search_radius_px", &a.search_radius_px);
  key("association.wide_search_radius_px", &a.wide_search_radius_px);
  key("association.min_guided_matches", &a.min_guided_matches);
  key("association.rematch_radius_px", &a.rematch_radius_px);
  key("association.ratio", &a.matcher.ratio);
  key("association.max_hamming", &a.matcher.max_hamming);
  key("association.max_l2", &a.matcher.max_l2);
  key("association.cross_check", &a.matcher.cross_check);
  key("association.clique_abs_tolerance_m", &a.clique.abs_tolerance_m);
  key("association.clique_depth_tolerance_per_m2", &a.clique.depth_tolerance_per_m2);
  key("association.clique_max_nodes", &a.clique.max_nodes);
}

template <typename Motion, typename Key>
void BindMotionKeys(Motion& m, Key& key) {
  key("motion.estimator", &m.estimator);
  key("motion.planar", &m.planar);
  key("motion.min_inliers", &m.min_inliers);
  key("motion.ransac_iterations", &m.ransac.max_iterations);
  key("motion.ransac_threshold_px", &m.ransac.reprojection_threshold_px);
  key("motion.refine_rounds", &m.refiner.rounds);
  key("motion.refine_iterations", &m.refiner.iterations);
  key("motion.use_stereo_residual", &m.refiner.use_stereo);
}

template <typename Keyframes, typename Key>
void BindKeyframeKeys(Keyframes& k, Key& key) {
  key("keyframes.min_tracked_ratio", &k.min_tracked_ratio);
  key("keyframes.min_tracked", &k.min_tracked);
  key("keyframes.max_frames_between", &k.max_frames_between);
  key("keyframes.max_distance_m", &k.max_distance_m);
  key("keyframes.every_frame_above_offset_px", &k.every_frame_above_offset_px);
}

template <typename Window, typename Key>
void BindWindowKeys(Window& w, Key& key) {
  key("window.size", &w.size);
  key("window.fixed_keyframes", &w.fixed_keyframes);
  key("window.solve_every", &w.solve_every);
  key("window.apply_after_frames", &w.apply_after_frames);
}

// The keys shared by the two backend sections, `prefix` "backend." or "backend.batch.".
template <typename Bundle, typename Key>
void BindBundleKeys(const std::string& prefix, Bundle& b, Key& key) {
  key(prefix + "max_iterations", &b.max_iterations);
  key(prefix + "loss", &b.loss);
  key(prefix + "loss_scale", &b.loss_scale);
  key(prefix + "use_alignment_residual", &b.use_alignment_residual);
  key(prefix + "alignment_weight", &b.alignment_weight);
  key(prefix + "alignment_min_disparity_px", &b.alignment_min_disparity_px);
  key(prefix + "chi2_threshold", &b.chi2_threshold);
  key(prefix + "chi2_threshold_mono", &b.chi2_threshold_mono);
  key(prefix + "outlier_rounds", &b.outlier_rounds);
  key(prefix + "refine_iterations_after_culling", &b.refine_iterations_after_culling);
  key(prefix + "num_threads", &b.num_threads);
  key(prefix + "min_landmark_depth", &b.min_landmark_depth);
  key(prefix + "max_landmark_depth", &b.max_landmark_depth);
  key(prefix + "stereo_residual", &b.stereo_residual);
  key(prefix + "disparity_sigma_ratio", &b.disparity_sigma_ratio);
}

// The "backend." section: the window's bundle adjustment and the disparity offset.
template <typename Options, typename Key>
void BindWindowBackendKeys(Options* o, Key& key) {
  BindBundleKeys("backend.", o->optimizer.bundle, key);
  key("backend.max_solver_time_s", &o->optimizer.max_solver_time_s);
  key("backend.host_disparity_landmarks", &o->optimizer.host_disparity_landmarks);
  key("backend.estimate_disparity_offset", &o->disparity_offset.estimate);
  key("backend.disparity_offset_px", &o->disparity_offset.offset_px);
  key("backend.disparity_offset_prior_sigma_px", &o->disparity_offset.prior_sigma_px);
  key("backend.disparity_offset_min_travel_baselines", &o->disparity_offset.min_travel_baselines);
  key("backend.estimate_time_offset", &o->disparity_offset.estimate_time_offset);
  key("backend.time_offset_prior_sigma_ms", &o->disparity_offset.time_offset_prior_sigma_ms);
  key("backend.disparity_offset_profile_rows", &o->disparity_offset.profile_rows);
  key("backend.disparity_offset_profile_columns", &o->disparity_offset.profile_columns);
  key("backend.estimate_disparity_field", &o->disparity_offset.estimate_field);
  key("backend.disparity_field_prior_sigma_px", &o->disparity_offset.field_prior_sigma_px);
  key("backend.disparity_field_rows_px", &o->disparity_offset.field_rows_px);
  key("backend.disparity_field_columns_px", &o->disparity_offset.field_columns_px);
}

template <typename Batch, typename Key>
void BindBatchKeys(Batch& b, Key& key) {
  BindBundleKeys("backend.batch.", b.bundle, key);
  key("backend.batch.block_keyframes", &b.block_keyframes);
  key("backend.batch.block_overlap", &b.block_overlap);
  key("backend.batch.dense_schur_max_keyframes", &b.dense_schur_max_keyframes);
}

template <typename Loops, typename Key>
void BindLoopKeys(Loops& l, Key& key) {
  key("loops.enable", &l.enable);
  key("loops.min_path_m", &l.min_path_m);
  key("loops.min_radius_m", &l.min_radius_m);
  key("loops.drift_percent", &l.drift_percent);
  key("loops.max_radius_m", &l.max_radius_m);
  key("loops.max_view_angle_deg", &l.max_view_angle_deg);
  key("loops.candidates_per_keyframe", &l.candidates_per_keyframe);
  key("loops.max_features", &l.max_features);
  key("loops.ratio", &l.matcher.ratio);
  key("loops.ransac_iterations", &l.ransac.max_iterations);
  key("loops.ransac_threshold_px", &l.ransac.reprojection_threshold_px);
  key("loops.min_inliers", &l.min_inliers);
  key("loops.min_inlier_ratio", &l.min_inlier_ratio);
  key("loops.max_rotation_drift_deg", &l.max_rotation_drift_deg);
  key("loops.rotation_drift_deg_per_100m", &l.rotation_drift_deg_per_100m);
  key("loops.neighbour_keyframes", &l.neighbour_keyframes);
  key("loops.agreement_m", &l.agreement_m);
  key("loops.agreement_deg", &l.agreement_deg);
  key("loops.odometry_sigma_m", &l.odometry_sigma_m);
  key("loops.odometry_sigma_ratio", &l.odometry_sigma_ratio);
  key("loops.odometry_sigma_deg", &l.odometry_sigma_deg);
  key("loops.loop_sigma_m", &l.loop_sigma_m);
  key("loops.loop_sigma_deg", &l.loop_sigma_deg);
  key("loops.loop_loss_scale", &l.loop_loss_scale);
  key("loops.pose_graph_iterations", &l.pose_graph_iterations);
  key("loops.refine", &l.refine);
  key("loops.refine_block_keyframes", &l.refine_block_keyframes);
}

// The whole table. Each backend section is passed to section_read() as soon as its keys are read
// (it is validated there, so that its errors come first, as they always have).
template <typename Options, typename Key, typename SectionRead>
void BindOdometryKeys(Options* o, Key&& key, SectionRead&& section_read) {
  BindOdometryModeKeys(o, key);
  BindFeatureKeys(o->frontend.features, key);
  BindStereoKeys(o->frontend.stereo, key);
  BindAssociationKeys(o->frontend.association, key);
  BindMotionKeys(o->frontend.motion, key);
  key("frontend.threads", &o->frontend.threads);
  BindKeyframeKeys(o->keyframes, key);
  BindWindowKeys(o->window, key);
  BindWindowBackendKeys(o, key);
  section_read(o->optimizer);
  BindBatchKeys(o->batch, key);
  section_read(o->batch);
  BindLoopKeys(o->loops, key);
  section_read(o->loops);
}

// The key bound to the field at `field` of `options`; empty when no key is.
std::string KeyOfField(const OdometryOptions& options, const void* field) {
  std::string found;
  BindOdometryKeys(
      &options,
      [&](const std::string& key, const auto* bound) {
        if (static_cast<const void*>(bound) == field) found = key;
      },
      [](const auto&) {});
  return found;
}

// Throws the configuration error of `e`, a bad field of `options`: its key, and in the message
// the key of the other field it names.
[[noreturn]] void ThrowKeyedError(const OdometryOptions& options, const OptionError& e) {
  const std::string key = KeyOfField(options, e.field());
  if (key.empty()) throw e;  // a field without a key: the message as it stands
  const std::string other = e.other() ? KeyOfField(options, e.other()) : "";
  ThrowConfigError(key, e.Message(other.empty() ? "another option" : other));
}

// A scalar as YAML writes it: plain when it is a word or a number, else double-quoted.
std::string YamlScalar(const std::string& text) {
  const bool plain = !text.empty() && text.find_first_not_of(
                                          "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ"
                                          "0123456789_.+-") == std::string::npos;
  if (plain) return text;
  std::string quoted = "\"";
  for (const char c : text) {
    if (c == '"' || c == '\\') quoted += '\\';
    quoted += c;
  }
  return quoted + "\"";
}

// The keys' nested maps: each entry a leaf (value) or a map (entries), in the order of the first
// key under it.
struct YamlEntry {
  std::string name;
  std::string value;
  std::vector<YamlEntry> entries;

  void Insert(const std::string& key, const std::string& leaf_value) {
    const size_t dot = key.find('.');
    if (dot == std::string::npos) {
      entries.push_back({key, leaf_value, {}});
      return;
    }
    const std::string map = key.substr(0, dot);
    auto it = std::find_if(entries.begin(), entries.end(),
                           [&](const YamlEntry& e) { return e.name == map && !e.entries.empty(); });
    if (it == entries.end()) it = entries.insert(entries.end(), {map, "", {}});
    it->Insert(key.substr(dot + 1), leaf_value);
  }

  void Write(const std::string& indent, std::ostringstream* out) const {
    for (const YamlEntry& e : entries) {
      if (e.entries.empty()) {
        *out << indent << e.name << ": " << YamlScalar(e.value) << "\n";
      } else {
        *out << indent << e.name << ":\n";
        e.Write(indent + "  ", out);
      }
    }
  }
};

}  // namespace

void ValidateOdometryOptions(const OdometryOptions& options) {
  try {
    options.Validate();
  } catch (const OptionError& e) {
    ThrowKeyedError(options, e);
  }
}

OdometryOptions LoadOdometryOptions(const std::string& path) {
  OdometryOptions options;
  ConfigReader config = path.empty() ? ConfigReader() : ConfigReader::FromFile(path);
  try {
    try {
      BindOdometryKeys(
          &options, [&](const std::string& key, auto* field) { config.Get(key, field); },
          [](const auto& section) { section.Validate(); });
      config.RejectUnknownKeys();
      options.Validate();
    } catch (const OptionError& e) {
      ThrowKeyedError(options, e);
    }
  } catch (const InputError& e) {
    const std::string what = e.what();
    if (path.empty() || what.rfind(path, 0) == 0) throw;
    throw InputError(path + ": " + what);
  }
  return options;
}

std::vector<std::pair<std::string, std::string>> OdometryConfigValues(
    const OdometryOptions& options) {
  std::vector<std::pair<std::string, std::string>> values;
  BindOdometryKeys(
      &options,
      [&](const std::string& key, const auto* field) {
        values.emplace_back(key, ConfigValueText(*field));
      },
      [](const auto&) {});
  return values;
}

std::string OdometryConfigYaml(const OdometryOptions& options, const std::string& comment) {
  std::ostringstream out;
  out << "%YAML:1.0\n";
  // Each line of the comment, wrapped at spaces to 100 columns.
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) {
    std::string text = "#";
    std::istringstream words(line);
    for (std::string word; words >> word;) {
      if (text.size() > 2 && text.size() + 1 + word.size() > 100) {
        out << text << "\n";
        text = "#";
      }
      text += " " + word;
    }
    out << text << "\n";
  }
  YamlEntry root;
  for (const auto& [key, value] : OdometryConfigValues(options)) root.Insert(key, value);
  root.Write("", &out);
  return out.str();
}

}  // namespace stereovo
