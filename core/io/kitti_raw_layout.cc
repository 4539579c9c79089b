#include "core/io/kitti_raw_layout.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "core/io/gray_image.h"
#include "core/io/image_folder.h"
#include "core/io/kitti_raw_calib.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

namespace {

// One camera of a drive: its images in name order and their times.
struct CameraFolder {
  std::vector<std::string> paths;
  std::vector<int64_t> ns;
};

CameraFolder ReadCameraFolder(const fs::path& camera) {
  std::error_code ec;
  if (!fs::is_directory(camera / "data", ec)) {
    ThrowInputError((camera / "data").string(), 0,
                    "folder is missing: a KITTI raw drive has image_00/data/ and image_01/data/ "
                    "(the colour pair image_02/, image_03/)");
  }
  CameraFolder folder;
  folder.paths = ListImageFolder((camera / "data").string(), /*numbered=*/false);
  const std::string times = (camera / "timestamps.txt").string();
  if (!fs::is_regular_file(times, ec)) ThrowInputError(times, 0, "timestamps file is missing");
  folder.ns = ReadKittiDateTimes(times);
  if (folder.ns.size() != folder.paths.size()) {
    ThrowInputError(times, 0,
                    "has " + std::to_string(folder.ns.size()) + " timestamps for " +
                        std::to_string(folder.paths.size()) + " images in " +
                        (camera / "data").string());
  }
  return folder;
}

int64_t MedianInterval(const std::vector<int64_t>& ns) {
  if (ns.size() < 2) return 100000000;  // 0.1 s: KITTI's 10 Hz
  std::vector<int64_t> steps;
  for (size_t i = 1; i < ns.size(); ++i) steps.push_back(ns[i] - ns[i - 1]);
  std::nth_element(steps.begin(), steps.begin() + static_cast<long>(steps.size() / 2), steps.end());
  return steps[steps.size() / 2];
}

std::string Seconds(int64_t ns) { return std::to_string(static_cast<double>(ns) * 1e-9); }

// Pairs the two cameras' images: by index where they agree in number and time, else by time
// within a quarter of the left camera's frame interval; what has no partner is skipped and
// named in contents->warnings.
void PairImages(const CameraFolder& left, const CameraFolder& right, SequenceContents* contents) {
  const int64_t tolerance = MedianInterval(left.ns) / 4;
  size_t i = 0, j = 0;
  std::vector<std::string> skipped;
  while (i < left.paths.size() && j < right.paths.size()) {
    const int64_t d = left.ns[i] - right.ns[j];
    if (std::abs(d) <= tolerance) {
      contents->left_paths.push_back(left.paths[i]);
      contents->right_paths.push_back(right.paths[j]);
      contents->timestamps_ns.push_back(left.ns[i]);
      ++i;
      ++j;
    } else if (d < 0) {
      skipped.push_back(left.paths[i++]);
    } else {
      skipped.push_back(right.paths[j++]);
    }
  }
  for (; i < left.paths.size(); ++i) skipped.push_back(left.paths[i]);
  for (; j < right.paths.size(); ++j) skipped.push_back(right.paths[j]);
  for (const std::string& path : skipped) {
    contents->warnings.push_back(path + ": no image of the other camera within " +
                                 Seconds(tolerance) + " s; skipped");
  }
}

bool HasCamera(const std::string& dir, const char* camera) {
  std::error_code ec;
  return fs::is_directory(fs::path(dir) / camera / "data", ec);
}

}  // namespace

bool IsKittiRawLayout(const std::string& dir) {
  for (const char* camera : {"image_00", "image_01", "image_02", "image_03"}) {
    if (HasCamera(dir, camera)) return true;
  }
  return false;
}

bool IsKittiRawColorOnly(const std::string& dir) {
  return !HasCamera(dir, "image_00") && !HasCamera(dir, "image_01") &&
         (HasCamera(dir, "image_02") || HasCamera(dir, "image_03"));
}

StereoSequence OpenKittiRawSequence(const std::string& dir, bool color) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowInputError(dir, 0, "sequence folder does not exist");
  const fs::path root = fs::absolute(fs::path(dir), ec).lexically_normal();
  SequenceContents contents;
  contents.dir = dir;
  contents.layout = color ? "kitti_raw_color" : "kitti_raw";
  const CameraFolder left = ReadCameraFolder(root / (color ? "image_02" : "image_00"));
  const CameraFolder right = ReadCameraFolder(root / (color ? "image_03" : "image_01"));
  PairImages(left, right, &contents);
  if (contents.left_paths.empty()) ThrowInputError(dir, 0, "no image pair taken at one time");
  contents.timestamps.reserve(contents.timestamps_ns.size());
  for (const int64_t ns : contents.timestamps_ns) {
    contents.timestamps.push_back(static_cast<double>(ns) * 1e-9);
  }
  contents.has_times = true;

  fs::path calib = root / "calib_cam_to_cam.txt";
  if (!fs::is_regular_file(calib, ec)) calib = root.parent_path() / "calib_cam_to_cam.txt";
  if (!fs::is_regular_file(calib, ec)) {
    ThrowInputError(calib.string(), 0,
                    "calibration file is missing (a raw drive's calib_cam_to_cam.txt is in its "
                    "date folder)");
  }
  contents.calibration_source = calib.string();
  StereoRig rig =
      color ? LoadKittiRawCalib(calib.string(), 2, 3) : LoadKittiRawCalib(calib.string(), 0, 1);
  const cv::Mat first = ReadGrayImage(contents.left_paths.front());
  const PublishedRectification& rect = *rig.rectification;
  if (first.cols == rect.width && first.rows == rect.height) {
    contents.camera = PublishedCamera(rect, contents.calibration_source);
    contents.T_cam0_rect = PublishedLeftToFirst(rect);
  } else if (first.cols == rig.cam0.width && first.rows == rig.cam0.height) {
    contents.rig = std::move(rig);
  } else {
    ThrowInputError(contents.left_paths.front(), 0,
                    "image size " + std::to_string(first.cols) + "x" + std::to_string(first.rows) +
                        " is neither the rectified S_rect_00 " + std::to_string(rect.width) + "x" +
                        std::to_string(rect.height) + " nor the raw S_00 " +
                        std::to_string(rig.cam0.width) + "x" + std::to_string(rig.cam0.height) +
                        " of " + contents.calibration_source);
  }
  return StereoSequence::Open(std::move(contents));
}

}  // namespace stereovo
