#include "backend/odometry_config.h"

#include <charconv>
#include <cstdint>
#include <type_traits>

#include "core/config/config_reader.h"
#include "core/util/enum_names.h"
#include "core/util/error.h"

namespace stereovo {
namespace {

// The keys shared by the two backend sections, `prefix` "backend." or "backend.batch.".
template <typename Options, typename Key>
void BindBundleKeys(const std::string& prefix, Options* o, Key& key) {
  key(prefix + "max_iterations", &o->max_iterations);
  key(prefix + "loss", &o->loss);
  key(prefix + "loss_scale", &o->loss_scale);
  key(prefix + "use_alignment_residual", &o->use_alignment_residual);
  key(prefix + "alignment_weight", &o->alignment_weight);
  key(prefix + "alignment_min_disparity_px", &o->alignment_min_disparity_px);
  key(prefix + "chi2_threshold", &o->chi2_threshold);
  key(prefix + "chi2_threshold_mono", &o->chi2_threshold_mono);
  key(prefix + "outlier_rounds", &o->outlier_rounds);
  key(prefix + "refine_iterations_after_culling", &o->refine_iterations_after_culling);
  key(prefix + "num_threads", &o->num_threads);
  key(prefix + "min_landmark_depth", &o->min_landmark_depth);
  key(prefix + "max_landmark_depth", &o->max_landmark_depth);
  key(prefix + "stereo_residual", &o->stereo_residual);
  key(prefix + "disparity_sigma_ratio", &o->disparity_sigma_ratio);
}

// The key table: key(name, &field) for every configuration key, in reading order. Each backend
// section is passed to section_read() as soon as its keys are read (it is validated there, so
// that its errors come first, as they always have).
template <typename Key, typename SectionRead>
void BindOdometryKeys(OdometryOptions* o, Key&& key, SectionRead&& section_read) {
  key("odometry.mode", &o->mode);
  key("odometry.seed", &o->seed);
  key("odometry.refine", &o->refine);

  FeatureOptions& f = o->frontend.features;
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

  StereoOptions& s = o->frontend.stereo;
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

  AssociationOptions& a = o->frontend.association;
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

  MotionOptions& m = o->frontend.motion;
  key("motion.estimator", &m.estimator);
  key("motion.planar", &m.planar);
  key("motion.min_inliers", &m.min_inliers);
  key("motion.ransac_iterations", &m.ransac.max_iterations);
  key("motion.ransac_threshold_px", &m.ransac.reprojection_threshold_px);
  key("motion.refine_rounds", &m.refiner.rounds);
  key("motion.refine_iterations", &m.refiner.iterations);
  key("motion.use_stereo_residual", &m.refiner.use_stereo);

  key("frontend.threads", &o->frontend.threads);

  key("keyframes.min_tracked_ratio", &o->keyframes.min_tracked_ratio);
  key("keyframes.min_tracked", &o->keyframes.min_tracked);
  key("keyframes.max_frames_between", &o->keyframes.max_frames_between);
  key("keyframes.max_distance_m", &o->keyframes.max_distance_m);
  key("keyframes.every_frame_above_offset_px", &o->keyframes.every_frame_above_offset_px);

  key("window.size", &o->window.size);
  key("window.fixed_keyframes", &o->window.fixed_keyframes);
  key("window.solve_every", &o->window.solve_every);
  key("window.apply_after_frames", &o->window.apply_after_frames);

  BindBundleKeys("backend.", &o->optimizer, key);
  key("backend.max_solver_time_s", &o->optimizer.max_solver_time_s);
  key("backend.host_disparity_landmarks", &o->optimizer.host_disparity_landmarks);
  key("backend.estimate_disparity_offset", &o->disparity_offset.estimate);
  key("backend.disparity_offset_prior_sigma_px", &o->disparity_offset.prior_sigma_px);
  key("backend.disparity_offset_min_travel_baselines", &o->disparity_offset.min_travel_baselines);
  key("backend.estimate_time_offset", &o->disparity_offset.estimate_time_offset);
  key("backend.time_offset_prior_sigma_ms", &o->disparity_offset.time_offset_prior_sigma_ms);
  section_read(o->optimizer);
  BindBundleKeys("backend.batch.", &o->batch, key);
  key("backend.batch.block_keyframes", &o->batch.block_keyframes);
  key("backend.batch.block_overlap", &o->batch.block_overlap);
  key("backend.batch.dense_schur_max_keyframes", &o->batch.dense_schur_max_keyframes);
  section_read(o->batch);
}

template <typename T>
void ReadKey(ConfigReader* config, const std::string& key, T* value) {
  if constexpr (std::is_same_v<T, uint64_t>) {  // odometry.seed: read as an int, not negative
    int number = static_cast<int>(*value);
    config->Get(key, &number);
    if (number < 0) ThrowConfigError(key, "must be >= 0");
    *value = static_cast<uint64_t>(number);
  } else {
    config->Get(key, value);
  }
}

template <typename T>
std::string ValueText(const T& value) {
  if constexpr (std::is_enum_v<T>) {
    return ToName(value);
  } else if constexpr (std::is_same_v<T, bool>) {
    return value ? "true" : "false";
  } else {
    char text[32];
    const std::to_chars_result end = std::to_chars(text, text + sizeof(text), value);
    return std::string(text, end.ptr);
  }
}

}  // namespace

OdometryOptions LoadOdometryOptions(const std::string& path) {
  OdometryOptions options;
  ConfigReader config = path.empty() ? ConfigReader() : ConfigReader::FromFile(path);
  try {
    BindOdometryKeys(
        &options, [&](const std::string& key, auto* field) { ReadKey(&config, key, field); },
        [](const auto& section) { section.Validate(); });
    config.RejectUnknownKeys();
    options.Validate();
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
  OdometryOptions copy = options;
  BindOdometryKeys(
      &copy,
      [&](const std::string& key, const auto* field) {
        values.emplace_back(key, ValueText(*field));
      },
      [](const auto&) {});
  return values;
}

}  // namespace stereovo
