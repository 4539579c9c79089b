#include "core/io/sequence_layout.h"

#include <filesystem>

#include "core/io/euroc_layout.h"
#include "core/io/kitti_layout.h"
#include "core/io/kitti_raw_layout.h"
#include "core/io/rig_layout.h"
#include "core/util/error.h"

namespace stereovo {

StereoSequence OpenSequence(const std::string& dir, SequenceLayout layout,
                            const std::string& camchain) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) {
    ThrowInputError(dir, 0, "sequence folder does not exist");
  }
  if (layout == SequenceLayout::kAuto) {
    if (IsRigLayout(dir)) {
      layout = SequenceLayout::kRig;
    } else if (IsKittiLayout(dir)) {
      layout = SequenceLayout::kKitti;
    } else if (IsKittiRawLayout(dir)) {
      layout =
          IsKittiRawColorOnly(dir) ? SequenceLayout::kKittiRawColor : SequenceLayout::kKittiRaw;
    } else if (IsEurocLayout(dir)) {
      layout = SequenceLayout::kEuroc;
    } else {
      ThrowInputError(dir, 0,
                      "not a sequence folder: expected the KITTI layout (image_0/, image_1/, "
                      "calib.txt), a KITTI raw drive (image_00/data/, image_01/data/), the EuRoC "
                      "layout (mav0/cam0/, mav0/cam1/) or a rig (left/, right/ and a "
                      "camchain.yaml)");
    }
  }
  if (!camchain.empty() && layout != SequenceLayout::kRig) {
    throw InputError("--rig is for --layout rig, not " + std::string(ToName(layout)));
  }
  switch (layout) {
    case SequenceLayout::kKitti:
      return OpenKittiSequence(dir);
    case SequenceLayout::kKittiRaw:
      return OpenKittiRawSequence(dir);
    case SequenceLayout::kKittiRawColor:
      return OpenKittiRawSequence(dir, /*color=*/true);
    case SequenceLayout::kEuroc:
      return OpenEurocSequence(dir);
    case SequenceLayout::kRig:
    case SequenceLayout::kAuto:
      break;
  }
  return OpenRigSequence(dir, camchain);
}

}  // namespace stereovo
