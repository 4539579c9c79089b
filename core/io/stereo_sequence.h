#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "core/frame/stereo_frame.h"
#include "core/geometry/camera.h"
#include "core/geometry/se3.h"
#include "core/io/stereo_rectifier.h"
#include "core/io/stereo_rig.h"
#include "core/util/stage_timer.h"

namespace stereovo {

// What a layout reader (kitti_layout.h, euroc_layout.h, rig_layout.h) found in a sequence
// folder: the image pairs in order, their times and the calibration.
struct SequenceContents {
  std::string dir;
  std::string layout;  // "kitti", "euroc" or "rig"
  std::vector<std::string> left_paths;
  std::vector<std::string> right_paths;
  std::vector<double> timestamps;      // seconds, one per pair
  std::vector<int64_t> timestamps_ns;  // exact, when the layout stores integer nanoseconds
  bool has_times = false;              // false: 0.1 s steps were assumed
  // Rectified layouts (KITTI): the calibration, its size taken from the first pair.
  StereoCamera camera;
  std::string calibration_source;  // file named in calibration errors
  // Raw rigs (EuRoC, Kalibr, KITTI raw): rectified on load.
  std::optional<StereoRig> rig;
  // Rectified layouts whose poses are wanted in another camera's frame (KITTI raw's colour pair,
  // written as the rectified camera 00): maps the left camera's coordinates into that frame.
  std::optional<Pose> T_cam0_rect;
  // What the reader left out or assumed, for the user (e.g. images without a partner).
  std::vector<std::string> warnings;
};

// Fills contents->timestamps (and has_times) from the times file `path` when it exists, checked
// to have one time per left image; else 0.1 s steps. With `exact_ns` a file of plain decimals
// also fills timestamps_ns. Throws InputError naming the file.
void ReadSequenceTimes(const std::string& path, bool exact_ns, SequenceContents* contents);

// A stereo sequence of any layout, read one pair at a time (never held in memory). Opening
// decodes the first pair and checks its size; a raw rig is rectified with StereoRectifier, the
// remap done by Read() (on the prefetch workers in a run, off the tracking thread). Poses the
// odometry estimates are of the rectified left camera; OutputPose() turns them into poses of
// the raw cam0 (or of the body, with T_body_cam0), which is what the files hold.
class StereoSequence {
 public:
  // Throws InputError naming the offending file.
  static StereoSequence Open(SequenceContents contents);

  size_t size() const { return left_paths_.size(); }
  // The rectified pair's camera, what the odometry works with.
  const StereoCamera& camera() const { return camera_; }
  const std::vector<double>& timestamps() const { return timestamps_; }
  const std::vector<int64_t>& timestamps_ns() const { return timestamps_ns_; }
  bool has_times_file() const { return has_times_; }
  const std::string& dir() const { return dir_; }
  const std::string& layout() const { return layout_; }
  const std::string& left_path(size_t i) const { return left_paths_[i]; }
  const std::string& right_path(size_t i) const { return right_paths_[i]; }
  // Rectified on load (a raw rig) or given rectified (KITTI).
  bool rectified_on_load() const { return rectifier_ != nullptr; }
  // Maps rectified left-camera coordinates into the raw left camera's (identity for KITTI).
  const Pose& T_cam0_rect() const { return T_cam0_rect_; }
  const std::optional<Pose>& T_body_cam0() const { return T_body_cam0_; }
  const std::vector<std::string>& warnings() const { return warnings_; }

  // Decodes (and rectifies) pair i, 8-bit gray. Throws InputError naming the file when it is
  // unreadable or its size differs from the calibration's. Times "rectify" into `times`.
  StereoFrame Read(size_t i, StageTimes* times = nullptr) const;

  // T_first_i of the rectified left camera, as the odometry gives it, re-expressed as the
  // motion of the raw left camera (body: of the body frame, through T_body_cam0).
  Pose OutputPose(const Pose& T_rect, bool body_frame) const;

 private:
  struct DecodedPair {
    std::mutex mutex;
    cv::Mat left, right;
  };

  std::string dir_;
  std::string layout_;
  StereoCamera camera_;
  int raw_width_ = 0, raw_height_ = 0;
  std::vector<std::string> left_paths_;
  std::vector<std::string> right_paths_;
  std::vector<double> timestamps_;
  std::vector<int64_t> timestamps_ns_;
  bool has_times_ = false;
  std::shared_ptr<const StereoRectifier> rectifier_;
  Pose T_cam0_rect_ = Pose::Identity();
  std::optional<Pose> T_body_cam0_;
  std::vector<std::string> warnings_;
  std::shared_ptr<DecodedPair> first_pair_;  // decoded by Open(), handed to the first Read(0)
};

}  // namespace stereovo
