#pragma once

#include <array>
#include <string>

#include "core/io/stereo_sequence.h"
#include "core/util/enum_names.h"

namespace stereovo {

// The folder layouts a sequence can come in (kitti_layout.h, euroc_layout.h, rig_layout.h);
// auto detects it.
// kitti_raw reads a raw drive's gray pair (cameras 00, 01), kitti_raw_color its colour pair
// (02, 03).
enum class SequenceLayout { kAuto, kKitti, kKittiRaw, kKittiRawColor, kEuroc, kRig };
constexpr std::array<EnumName<SequenceLayout>, 6> EnumNames(SequenceLayout) {
  return {{{SequenceLayout::kAuto, "auto"},
           {SequenceLayout::kKitti, "kitti"},
           {SequenceLayout::kKittiRaw, "kitti_raw"},
           {SequenceLayout::kKittiRawColor, "kitti_raw_color"},
           {SequenceLayout::kEuroc, "euroc"},
           {SequenceLayout::kRig, "rig"}}};
}

// Opens `dir` in `layout` (auto: KITTI when image_0/, image_1/ or calib.txt is there, a KITTI raw
// drive when image_0x/data/ is (its gray pair; the colour pair when it has no other), EuRoC when
// mav0/ or cam0/ is, a rig when left/ and right/ are). `camchain` is the Kalibr calibration of a
// rig (empty: DIR/camchain.yaml); giving one with another layout is an error. Throws InputError.
StereoSequence OpenSequence(const std::string& dir, SequenceLayout layout,
                            const std::string& camchain = "");

}  // namespace stereovo
