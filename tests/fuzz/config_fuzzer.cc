// libFuzzer target for LoadOdometryOptions (YAML configuration through cv::FileStorage).
#include <cstddef>
#include <cstdint>

#include "backend/odometry_config.h"
#include "core/util/error.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string& path = stereovo::fuzz::WriteInput("config", ".yaml", data, size);
  try {
    const stereovo::OdometryOptions options = stereovo::LoadOdometryOptions(path);
    options.Validate();  // what loads must also pass validation
  } catch (const stereovo::InputError&) {
  }
  return 0;
}
