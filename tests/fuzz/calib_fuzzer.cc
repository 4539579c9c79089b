// libFuzzer target for LoadKittiCalib (calib.txt). Only InputError may escape the parser.
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "core/io/kitti_calib.h"
#include "core/util/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = stereovo::fuzz::WriteInput("calib", ".txt", data, size);
  try {
    const stereovo::StereoCamera cam = stereovo::LoadKittiCalib(path);
    // A calibration that loads must be usable: positive, finite focal lengths and baseline.
    if (!(cam.fx > 0.0 && cam.fy > 0.0 && cam.baseline > 0.0) || !std::isfinite(cam.fx) ||
        !std::isfinite(cam.fy) || !std::isfinite(cam.baseline) || !std::isfinite(cam.cx) ||
        !std::isfinite(cam.cy)) {
      __builtin_trap();
    }
  } catch (const stereovo::InputError&) {
  }
  return 0;
}
