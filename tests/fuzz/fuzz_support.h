#pragma once

// Shared helpers for the libFuzzer targets: every target writes the input bytes to one file per
// process (the parsers under test read paths, not buffers) and lets only InputError through.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <string>

#include <opencv2/core/utility.hpp>

namespace stereovo::fuzz {

// Writes the bytes to /tmp/stereovo_fuzz_<name>_<pid><suffix>, reused across iterations.
inline const std::string& WriteInput(const char* name, const char* suffix, const uint8_t* data,
                                     size_t size) {
  static const std::string path = [&] {
    // Silence OpenCV's own error banner; the parsers turn cv::Exception into InputError.
    cv::redirectError([](int, const char*, const char*, const char*, int, void*) { return 0; });
    return std::string("/tmp/stereovo_fuzz_") + name + "_" + std::to_string(::getpid()) + suffix;
  }();
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr) __builtin_trap();
  if (size > 0 && std::fwrite(data, 1, size, f) != size) __builtin_trap();
  std::fclose(f);
  return path;
}

}  // namespace stereovo::fuzz
