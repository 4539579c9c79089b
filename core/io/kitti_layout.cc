#include "core/io/kitti_layout.h"

#include <filesystem>

#include "core/io/image_folder.h"
#include "core/io/kitti_calib.h"
#include "core/io/trajectory_io.h"
#include "core/util/error.h"

namespace stereovo {

namespace fs = std::filesystem;

bool IsKittiLayout(const std::string& dir) {
  std::error_code ec;
  const fs::path root(dir);
  return fs::is_directory(root / "image_0", ec) || fs::is_directory(root / "image_1", ec) ||
         fs::is_regular_file(root / "calib.txt", ec);
}

StereoSequence OpenKittiSequence(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) ThrowInputError(dir, 0, "sequence folder does not exist");
  SequenceContents contents;
  contents.dir = dir;
  contents.layout = "kitti";
  const fs::path root(dir);
  contents.left_paths = ListImageFolder((root / "image_0").string(), /*numbered=*/true);
  contents.right_paths = ListImageFolder((root / "image_1").string(), /*numbered=*/true);
  const size_t n = contents.left_paths.size();
  if (n != contents.right_paths.size()) {
    ThrowInputError(dir, 0,
                    "left and right image counts differ: image_0 has " + std::to_string(n) +
                        ", image_1 has " + std::to_string(contents.right_paths.size()));
  }
  const std::string calib = (root / "calib.txt").string();
  if (!fs::is_regular_file(calib, ec)) ThrowInputError(calib, 0, "calibration file is missing");
  contents.camera = LoadKittiCalib(calib);
  contents.calibration_source = calib;

  ReadSequenceTimes((root / "times.txt").string(), /*exact_ns=*/false, &contents);
  return StereoSequence::Open(std::move(contents));
}

}  // namespace stereovo
