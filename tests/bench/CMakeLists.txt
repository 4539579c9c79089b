# Google Benchmark micro-benchmarks of the hot stages (one executable, build/bin/stereovo_bench).
# Added by the top-level CMakeLists.txt when find_package(benchmark) succeeds. The frontend
# benchmarks read ../shared/data/kitti/sequences/06 relative to STEREOVO_SOURCE_DIR and skip
# themselves when it is missing. The backend ones reuse the synthetic window of the backend tests.
add_executable(stereovo_bench
  ${CMAKE_CURRENT_SOURCE_DIR}/stereovo_bench.cc
  ${PROJECT_SOURCE_DIR}/tests/support/synthetic_scene.cc)
target_include_directories(stereovo_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests)
# opencv_imgcodecs only here, to make the JPEG file of the JPEG decoding benchmark.
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
target_link_libraries(stereovo_bench PRIVATE stereovo_backend stereovo_eval stereovo_synth opencv_imgcodecs benchmark::benchmark)
target_compile_definitions(stereovo_bench PRIVATE STEREOVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
