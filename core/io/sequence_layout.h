#pragma once

#include <array>
#include <string>

#include "core/io/stereo_sequence.h"
#include "core/util/enum_names.h"

namespace stereovo {

// The folder layouts a sequence can come in (kitti_layout.h, euroc_layout.h, rig_layout.h);
// auto detects it.
enum class SequenceLayout { kAuto, kKitti, kKittiRaw, kEuroc, kRig };
constexpr std::array<EnumName<SequenceLayout>, 5> EnumNames(SequenceLayout) {
  return {{{SequenceLayout::kAuto, "auto"},
           {SequenceLayout::kKitti, "kitti"},
           {SequenceLayout::kKittiRaw, "kitti_raw"},
           {SequenceLayout::kEuroc, "euroc"},
           {SequenceLayout::kRig, "rig"}}};
}

// Opens `dir` in `layout` (auto: KITTI when image_0/, image_1/ or calib.txt is there, a KITTI raw
// drive when image_00/data/ or image_01/data/ is, EuRoC when mav0/ or cam0/ is, a rig when left/
// and right/ are). `camchain` is the Kalibr calibration of a
// rig (empty: DIR/camchain.yaml); giving one with another layout is an error. Throws InputError.
StereoSequence OpenSequence(const std::string& dir, SequenceLayout layout,
                            const std::string& camchain = "");

}  // namespace stereovo
