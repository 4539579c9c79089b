# libFuzzer targets for the text parsers and the image decoding (STEREOVO_BUILD_FUZZERS=ON, clang only).
# The libraries get -fsanitize=fuzzer-no-link so their code is coverage-instrumented too.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "STEREOVO_BUILD_FUZZERS needs clang: configure with CC=clang CXX=clang++")
endif()

set(STEREOVO_FUZZ_SANITIZERS address,undefined)
foreach(lib stereovo_util stereovo_geometry stereovo_io stereovo_eval stereovo_synth stereovo_frontend stereovo_backend)
  target_compile_options(${lib} PRIVATE
    -fsanitize=fuzzer-no-link,${STEREOVO_FUZZ_SANITIZERS} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
endforeach()

find_package(ZLIB REQUIRED)  # image_fuzzer recomputes PNG chunk CRCs
foreach(name calib poses times config image)
  add_executable(${name}_fuzzer ${CMAKE_CURRENT_SOURCE_DIR}/${name}_fuzzer.cc)
  target_compile_options(${name}_fuzzer PRIVATE
    -fsanitize=fuzzer,${STEREOVO_FUZZ_SANITIZERS} -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(${name}_fuzzer PRIVATE -fsanitize=fuzzer,${STEREOVO_FUZZ_SANITIZERS})
  target_link_libraries(${name}_fuzzer PRIVATE stereovo_backend stereovo_eval)
endforeach()
target_link_libraries(image_fuzzer PRIVATE ZLIB::ZLIB)
