#pragma once

#include <functional>
#include <map>
#include <memory>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>

#include "backend/odometry_options.h"
#include "backend/refinement_archive.h"
#include "backend/sliding_window_optimizer.h"
#include "backend/window_problem.h"
#include "core/geometry/se3.h"
#include "frontend/map_point.h"
#include "frontend/stereo_matcher.h"

namespace stereovo {

// One window solve: the problem built from the map, and the window as it was then, which
// applying the solution needs (keyframes and landmarks may have been added meanwhile).
struct WindowSolve {
  WindowProblem problem;                    // solved in place
  WindowSolveSummary summary;               // set by the solve
  int start = 0;                            // first keyframe of the window
  std::vector<Pose> T_w_c_before;           // window keyframe poses when the problem was built
  int first_new_landmark = 0;               // landmarks from this id on were created later
  std::vector<std::pair<int, int>> riders;  // left out, move with keyframe: (id, keyframe)
  double build_ms = 0.0;
  double solve_ms = 0.0;
};

// The map of the odometry: the pose of every keyframe, and the landmarks with their
// observations by the keyframes of the sliding window (the newest options.size keyframes).
// Keyframes are numbered from 0 in the order they were added; landmark ids grow the same way.
class WindowMap {
 public:
  struct Observation {
    int keyframe = 0;
    Eigen::Vector3d uvu;  // u_left, v, u_right (< 0: no stereo match)
    double sigma_px = 1.0;
  };
  struct Landmark {
    Eigen::Vector3d p_w;
    cv::Mat descriptor;
    int octave = 0;
    std::vector<Observation> observations;  // in the window
    int track_length = 1;                   // observations ever added (outliers included)
  };
  struct Keyframe {
    Pose T_w_c = Pose::Identity();
    bool anchor = false;  // started after tracking loss: held fixed, it has no link to the past
    // WindowKeyframe::point_velocity: how static points move in this camera's frame
    Eigen::Matrix<double, 6, 1> point_velocity = Eigen::Matrix<double, 6, 1>::Zero();
  };
  // A feature of a new keyframe matched to a landmark: (landmark id, feature index).
  using Track = std::pair<int, int>;

  // With `keep_archive`, what leaves the window is kept for the batch refinement (archive()).
  // pixel_sigma(octave): the standard deviation of a keypoint's pixel position.
  WindowMap(const WindowOptions& options, bool keep_archive,
            std::function<double(int octave)> pixel_sigma);

  int num_keyframes() const { return static_cast<int>(keyframes_.size()); }
  const Keyframe& keyframe(int k) const { return keyframes_[static_cast<size_t>(k)]; }
  const Keyframe& newest_keyframe() const { return keyframes_.back(); }
  size_t num_landmarks() const { return landmarks_.size(); }
  const Landmark* FindLandmark(int id) const;
  const RefinementArchive& archive() const { return archive_; }

  // The landmarks as the frontend tracks against them, in id order.
  std::vector<MapPoint> TrackingPoints() const;

  // Adds a keyframe at T_w_c and returns its index. Its features in `tracks` extend the tracks
  // of those landmarks (where they still exist); its other features with depth become new
  // landmarks. `applied_offsets_px`: per feature, the disparity offset the features were
  // corrected for (CorrectDisparityOffset; none: 0); the observations keep the measured
  // u_right, the new landmarks the corrected points. `point_velocity`: Keyframe::point_velocity.
  int AddKeyframe(
      const Pose& T_w_c, bool anchor, const StereoFeatures& features,
      const std::vector<Track>& tracks, const std::vector<double>* applied_offsets_px = nullptr,
      const Eigen::Matrix<double, 6, 1>& point_velocity = Eigen::Matrix<double, 6, 1>::Zero());
  void ClearLandmarks() { landmarks_.clear(); }
  // Makes room in the window for the next keyframe: the observations of the keyframe leaving
  // it go, and so do landmarks left without any.
  void SlideWindow();

  // The bundle adjustment problem of the window; nullptr when it holds fewer than 2 keyframes.
  std::unique_ptr<WindowSolve> BuildWindowSolve() const;
  // Applies a usable solve built by BuildWindowSolve() and drops the observations it found to
  // be outliers; returns how many it dropped.
  int ApplyWindowSolve(const WindowSolve& solve);

  // Keyframes [0, num_archived_keyframes()) have left the window: with `keep_archive`, all
  // their observations are in the archive.
  int num_archived_keyframes() const { return WindowStart(); }
  // A batch refinement problem over keyframes [first, end), those before first_free (and
  // anchors) fixed, at their current poses: the archived observations by those keyframes and
  // the window's, over the landmarks that at least two of them observe, one of them free. The
  // points are the window's or, for landmarks that left it, the archive's. In id order.
  WindowProblem RefinementProblem(int first, int first_free, int end) const;
  // Drops from the archive the observations by keyframes before `keyframe`.
  void DropArchivedBefore(int keyframe) { archive_.DropBefore(keyframe); }
  // Sets the pose of keyframe k; for a refinement's results (the window's landmarks are moved
  // with SetLandmarkPoint).
  void SetKeyframePose(int k, const Pose& T_w_c) {
    keyframes_[static_cast<size_t>(k)].T_w_c = T_w_c;
  }
  // Sets the point of a landmark of the window; false when it has none.
  bool SetLandmarkPoint(int id, const Eigen::Vector3d& p_w);
  // The ids of the window's landmarks, in id order.
  std::vector<int> LandmarkIds() const;
  // The keyframes' poses and the window landmarks' points, to go back to later (a second
  // refinement pass starts from the map as the first found it).
  struct Geometry {
    std::vector<Pose> T_w_c;
    std::vector<std::pair<int, Eigen::Vector3d>> points;
  };
  Geometry SaveGeometry() const;
  void RestoreGeometry(const Geometry& geometry);

 private:
  int WindowStart() const;
  bool KeepsInArchive(const Landmark& landmark) const;

  WindowOptions options_;
  bool keep_archive_;
  std::function<double(int)> pixel_sigma_;
  std::vector<Keyframe> keyframes_;
  std::map<int, Landmark> landmarks_;  // ordered: iteration order (and so results) deterministic
  int next_landmark_id_ = 0;
  RefinementArchive archive_;
};

}  // namespace stereovo
