#include "core/io/stereo_sequence.h"

#include <filesystem>

#include "core/io/gray_image.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace {

std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h); }

}  // namespace

void ReadSequenceTimes(const std::string& path, bool exact_ns, SequenceContents* contents) {
  const size_t n = contents->left_paths.size();
  std::error_code ec;
  if (std::filesystem::is_regular_file(path, ec)) {
    contents->timestamps = ReadTimesFile(path, exact_ns ? &contents->timestamps_ns : nullptr);
    contents->has_times = true;
    if (contents->timestamps.size() != n) {
      ThrowInputError(path, 0,
                      "has " + std::to_string(contents->timestamps.size()) + " timestamps for " +
                          std::to_string(n) + " frames");
    }
  } else {
    contents->timestamps.resize(n);
    for (size_t i = 0; i < n; ++i) contents->timestamps[i] = 0.1 * static_cast<double>(i);
  }
}

StereoSequence StereoSequence::Open(SequenceContents contents) {
  if (contents.left_paths.empty()) ThrowInputError(contents.dir, 0, "no image pairs");
  if (contents.left_paths.size() != contents.right_paths.size() ||
      contents.timestamps.size() != contents.left_paths.size()) {
    ThrowInputError(contents.dir, 0, "internal: image and time lists differ in length");
  }
  StereoSequence seq;
  seq.dir_ = std::move(contents.dir);
  seq.layout_ = std::move(contents.layout);
  seq.left_paths_ = std::move(contents.left_paths);
  seq.right_paths_ = std::move(contents.right_paths);
  seq.timestamps_ = std::move(contents.timestamps);
  seq.timestamps_ns_ = std::move(contents.timestamps_ns);
  seq.has_times_ = contents.has_times;
  seq.warnings_ = std::move(contents.warnings);

  // The first pair fixes the image size; every later pair is checked against it.
  const cv::Mat left = ReadGrayImage(seq.left_paths_[0]);
  const cv::Mat right = ReadGrayImage(seq.right_paths_[0]);
  if (left.size() != right.size()) {
    ThrowInputError(seq.right_paths_[0], 0,
                    "size " + SizeText(right.cols, right.rows) + " differs from the left image's " +
                        SizeText(left.cols, left.rows));
  }
  if (contents.rig) {
    const StereoRig& rig = *contents.rig;
    if (left.cols != rig.cam0.width || left.rows != rig.cam0.height) {
      ThrowInputError(seq.left_paths_[0], 0,
                      "image size " + SizeText(left.cols, left.rows) + " differs from the " +
                          SizeText(rig.cam0.width, rig.cam0.height) + " resolution of " +
                          contents.calibration_source);
    }
    seq.rectifier_ = std::make_shared<StereoRectifier>(rig, contents.calibration_source);
    seq.camera_ = seq.rectifier_->camera();
    seq.T_cam0_rect_ = seq.rectifier_->T_cam0_rect();
    seq.T_body_cam0_ = rig.T_body_cam0;
  } else {
    seq.camera_ = contents.camera;
    if (contents.T_cam0_rect) seq.T_cam0_rect_ = *contents.T_cam0_rect;
    seq.camera_.width = left.cols;
    seq.camera_.height = left.rows;
    seq.camera_.Validate(contents.calibration_source);
  }
  seq.raw_width_ = left.cols;
  seq.raw_height_ = left.rows;
  // Kept for the first Read(0), which most runs start with: decoding it twice would delay the
  // first frame.
  seq.first_pair_ = std::make_shared<DecodedPair>();
  seq.first_pair_->left = left;
  seq.first_pair_->right = right;
  return seq;
}

StereoFrame StereoSequence::Read(size_t i, StageTimes* times) const {
  StereoFrame frame;
  frame.index = static_cast<int>(i);
  frame.timestamp = timestamps_[i];
  cv::Mat left, right;
  if (i == 0 && first_pair_) {
    const std::lock_guard<std::mutex> lock(first_pair_->mutex);
    left = std::move(first_pair_->left);  // taken once; later reads decode again
    right = std::move(first_pair_->right);
  }
  if (left.empty()) left = ReadGrayImage(left_paths_[i]);
  if (right.empty()) right = ReadGrayImage(right_paths_[i]);
  for (const auto* p : {&left_paths_[i], &right_paths_[i]}) {
    const cv::Mat& img = (p == &left_paths_[i]) ? left : right;
    if (img.cols != raw_width_ || img.rows != raw_height_) {
      ThrowInputError(*p, 0,
                      "image size " + SizeText(img.cols, img.rows) +
                          " differs from the sequence's " + SizeText(raw_width_, raw_height_));
    }
  }
  if (rectifier_) {
    Stopwatch watch;
    rectifier_->Rectify(left, right, &frame.left, &frame.right);
    if (times) times->Add("rectify", watch.ElapsedMs());
  } else {
    frame.left = std::move(left);
    frame.right = std::move(right);
  }
  return frame;
}

Pose StereoSequence::OutputPose(const Pose& T_rect, bool body_frame) const {
  Pose T = T_cam0_rect_ * T_rect * T_cam0_rect_.inverse();
  if (body_frame && T_body_cam0_) T = *T_body_cam0_ * T * T_body_cam0_->inverse();
  return T;
}

}  // namespace stereovo
