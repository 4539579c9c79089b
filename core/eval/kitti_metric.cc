#include "core/eval/kitti_metric.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/util/error.h"

namespace stereovo {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// The devkit's arithmetic, written once for S = float (the devkit's own types) and S = double.
template <typename S>
std::vector<S> Distances(const std::vector<Pose>& poses) {
  std::vector<S> dist;
  dist.reserve(poses.size());
  if (poses.empty()) return dist;
  dist.push_back(S(0));
  for (size_t i = 1; i < poses.size(); ++i) {
    const Eigen::Vector3d d = poses[i - 1].translation() - poses[i].translation();
    const S dx = static_cast<S>(d.x());
    const S dy = static_cast<S>(d.y());
    const S dz = static_cast<S>(d.z());
    dist.push_back(dist[i - 1] + std::sqrt(dx * dx + dy * dy + dz * dz));
  }
  return dist;
}

template <typename S>
int LastFrame(const std::vector<S>& dist, int first, S length) {
  for (size_t i = static_cast<size_t>(first); i < dist.size(); ++i) {
    if (dist[i] > dist[first] + length) return static_cast<int>(i);
  }
  return -1;
}

template <typename S>
S RotationError(const Eigen::Matrix4d& pose_error) {
  const S a = static_cast<S>(pose_error(0, 0));
  const S b = static_cast<S>(pose_error(1, 1));
  const S c = static_cast<S>(pose_error(2, 2));
  // a + b + c is summed in S; the devkit then subtracts 1.0 and halves in double.
  const S d = static_cast<S>(0.5 * ((a + b + c) - 1.0));
  return std::acos(std::max(std::min(d, S(1)), S(-1)));
}

template <typename S>
S TranslationError(const Eigen::Matrix4d& pose_error) {
  const S dx = static_cast<S>(pose_error(0, 3));
  const S dy = static_cast<S>(pose_error(1, 3));
  const S dz = static_cast<S>(pose_error(2, 3));
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

template <typename S>
std::vector<KittiSegmentError> SegmentErrors(const std::vector<Pose>& gt,
                                             const std::vector<Pose>& est,
                                             const KittiMetricOptions& options) {
  const std::vector<S> dist = Distances<S>(gt);
  std::vector<KittiSegmentError> errors;
  const int n = static_cast<int>(gt.size());
  for (int first = 0; first < n; first += options.step_frames) {
    const Eigen::Matrix4d gt_first_inv = gt[first].matrix().inverse();
    const Eigen::Matrix4d est_first_inv = est[first].matrix().inverse();
    for (const double length_m : options.lengths_m) {
      const S len = static_cast<S>(length_m);
      const int last = LastFrame<S>(dist, first, len);
      if (last == -1) continue;
      const Eigen::Matrix4d delta_gt = gt_first_inv * gt[last].matrix();
      const Eigen::Matrix4d delta_est = est_first_inv * est[last].matrix();
      const Eigen::Matrix4d pose_error = delta_est.inverse() * delta_gt;
      const S r_err = RotationError<S>(pose_error);
      const S t_err = TranslationError<S>(pose_error);
      KittiSegmentError e;
      e.first_frame = first;
      e.last_frame = last;
      e.length_m = length_m;
      e.t_err = static_cast<double>(t_err / len);
      e.r_err = static_cast<double>(r_err / len);
      errors.push_back(e);
    }
  }
  return errors;
}

template <typename S>
void Means(const std::vector<KittiSegmentError>& segments, const std::vector<double>& lengths_m,
           KittiMetricResult* result) {
  S t_sum = 0;
  S r_sum = 0;
  for (const KittiSegmentError& e : segments) {
    t_sum += static_cast<S>(e.t_err);
    r_sum += static_cast<S>(e.r_err);
  }
  const S count = static_cast<S>(segments.size());
  result->t_err = segments.empty() ? kNaN : static_cast<double>(t_sum / count);
  result->r_err = segments.empty() ? kNaN : static_cast<double>(r_sum / count);

  result->per_length.clear();
  for (const double length_m : lengths_m) {
    S t = 0;
    S r = 0;
    int num = 0;
    for (const KittiSegmentError& e : segments) {
      if (e.length_m != length_m) continue;
      t += static_cast<S>(e.t_err);
      r += static_cast<S>(e.r_err);
      ++num;
    }
    KittiLengthError le;
    le.length_m = length_m;
    le.segments = num;
    le.t_err = num == 0 ? kNaN : static_cast<double>(t / static_cast<S>(num));
    le.r_err = num == 0 ? kNaN : static_cast<double>(r / static_cast<S>(num));
    result->per_length.push_back(le);
  }
}

}  // namespace

void KittiMetricOptions::Validate() const {
  if (lengths_m.empty()) throw InputError("KITTI metric: no segment lengths given");
  for (size_t i = 0; i < lengths_m.size(); ++i) {
    const double len = lengths_m[i];
    if (!std::isfinite(len) || len <= 0.0) {
      throw InputError("KITTI metric: segment lengths must be positive, got " +
                       std::to_string(len));
    }
    if (std::find(lengths_m.begin(), lengths_m.begin() + i, len) != lengths_m.begin() + i) {
      throw InputError("KITTI metric: segment length " + std::to_string(len) + " given twice");
    }
  }
  if (step_frames < 1) {
    throw InputError("KITTI metric: step must be at least 1 frame, got " +
                     std::to_string(step_frames));
  }
}

double KittiMetricResult::r_err_deg_per_100m() const { return r_err * (180.0 / M_PI) * 100.0; }

std::vector<double> TrajectoryDistances(const std::vector<Pose>& poses) {
  return Distances<double>(poses);
}

int LastFrameFromSegmentLength(const std::vector<double>& dist, int first, double length) {
  return LastFrame<double>(dist, first, length);
}

std::vector<KittiSegmentError> ComputeKittiSegmentErrors(const std::vector<Pose>& gt,
                                                         const std::vector<Pose>& est,
                                                         const KittiMetricOptions& options) {
  options.Validate();
  if (gt.size() != est.size()) {
    throw InputError("KITTI metric: " + std::to_string(gt.size()) + " ground-truth poses but " +
                     std::to_string(est.size()) + " estimated poses");
  }
  if (options.precision == KittiPrecision::kDevkitFloat) {
    return SegmentErrors<float>(gt, est, options);
  }
  return SegmentErrors<double>(gt, est, options);
}

KittiMetricResult SummarizeKittiSegments(std::vector<KittiSegmentError> segments,
                                         const std::vector<double>& lengths_m,
                                         KittiPrecision precision) {
  KittiMetricResult result;
  if (precision == KittiPrecision::kDevkitFloat) {
    Means<float>(segments, lengths_m, &result);
  } else {
    Means<double>(segments, lengths_m, &result);
  }
  result.segments = std::move(segments);
  return result;
}

KittiMetricResult EvaluateKittiMetric(const std::vector<Pose>& gt, const std::vector<Pose>& est,
                                      const KittiMetricOptions& options) {
  return SummarizeKittiSegments(ComputeKittiSegmentErrors(gt, est, options), options.lengths_m,
                                options.precision);
}

KittiMetricResult PoolKittiResults(const std::vector<KittiMetricResult>& results,
                                   const KittiMetricOptions& options) {
  std::vector<KittiSegmentError> all;
  for (const KittiMetricResult& r : results) {
    all.insert(all.end(), r.segments.begin(), r.segments.end());
  }
  return SummarizeKittiSegments(std::move(all), options.lengths_m, options.precision);
}

}  // namespace stereovo
