#!/usr/bin/env bash
# Writes the JPEG seeds of the image fuzzer into tests/fuzz/corpus/image/: tiny files made with
# libjpeg-turbo's TurboJPEG API from a fixed gradient (gray baseline, gray progressive, color
# 4:2:0 and 4:4:4), a few hundred bytes each. Needs c++ and libturbojpeg0-dev.
#   tests/fuzz/make_jpeg_seeds.sh
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)
out=$root/tests/fuzz/corpus/image
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
cat >"$work/seeds.cc" <<'CC'
#include <turbojpeg.h>

#include <cstdio>
#include <string>
#include <vector>

int main(int argc, char** argv) {
  if (argc != 2) return 2;
  struct Seed {
    const char* name;
    int width, height, channels, subsampling, flags;
  };
  const Seed seeds[] = {{"gray8x8.jpg", 8, 8, 1, TJSAMP_GRAY, 0},
                        {"gray_progressive.jpg", 16, 9, 1, TJSAMP_GRAY, TJFLAG_PROGRESSIVE},
                        {"color420.jpg", 16, 16, 3, TJSAMP_420, 0},
                        {"color444.jpg", 11, 5, 3, TJSAMP_444, 0}};
  tjhandle handle = tjInitCompress();
  for (const Seed& s : seeds) {
    std::vector<unsigned char> pixels(s.width * s.height * s.channels);
    for (size_t i = 0; i < pixels.size(); ++i) pixels[i] = static_cast<unsigned char>(i * 37 % 251);
    unsigned char* jpeg = nullptr;
    unsigned long size = 0;
    if (tjCompress2(handle, pixels.data(), s.width, 0, s.height,
                    s.channels == 1 ? TJPF_GRAY : TJPF_RGB, &jpeg, &size, s.subsampling, 50,
                    s.flags) != 0) {
      std::fprintf(stderr, "%s: %s\n", s.name, tjGetErrorStr2(handle));
      return 1;
    }
    std::FILE* f = std::fopen((std::string(argv[1]) + "/" + s.name).c_str(), "wb");
    if (f == nullptr || std::fwrite(jpeg, 1, size, f) != size) return 1;
    std::fclose(f);
    tjFree(jpeg);
  }
  tjDestroy(handle);
  return 0;
}
CC
c++ -std=c++17 -O1 -o "$work/seeds" "$work/seeds.cc" -lturbojpeg
"$work/seeds" "$out"
ls -l "$out"/*.jpg
