find_package(GTest REQUIRED)
include(GoogleTest)
# The tests read and write images with OpenCV's codecs too (fixtures, and the cross-checks of
# core/io/*_image.cc against OpenCV's libpng and libjpeg); the libraries do not link them. zlib
# compresses the hand-made PNG files of tests/core/io/png_test_util.h, and TurboJPEG writes the
# JPEG files OpenCV cannot (chroma subsamplings, CMYK).
find_package(OpenCV 4 REQUIRED COMPONENTS imgcodecs)
find_package(ZLIB REQUIRED)

# One test executable per area; each file below the folder is one component's tests, in
# sub-folders that mirror the sources (tests/core/io/kitti_layout_test.cc tests
# core/io/kitti_layout.cc). Every suite gets the shared helpers: test_support.cc, and the
# synthetic images and bundle adjustment scenes of tests/support.
function(stereovo_test_suite name folder)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name} ${srcs} ${CMAKE_CURRENT_SOURCE_DIR}/test_support.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/support/synthetic_scene.cc
                 ${CMAKE_CURRENT_SOURCE_DIR}/support/street_drive.cc)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_link_libraries(${name} PRIVATE stereovo_backend stereovo_diagnostics stereovo_eval stereovo_synth
                        opencv_imgcodecs ZLIB::ZLIB
                        PkgConfig::STEREOVO_TURBOJPEG GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    STEREOVO_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    STEREOVO_BINARY="$<TARGET_FILE:stereovo>")
  add_dependencies(${name} stereovo)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 900)
endfunction()

stereovo_test_suite(test_core core)
stereovo_test_suite(test_synth synth)
stereovo_test_suite(test_frontend frontend)
stereovo_test_suite(test_backend backend)
stereovo_test_suite(test_integration integration)
# The command line's own logic that is worth a unit test (the shard plan and result files of
# `benchmark` and its child-process loop, the verdict of `calib-check`, the mode a command runs in,
# the progress line); the stereovo executable compiles these sources too.
stereovo_test_suite(test_apps apps)
target_sources(test_apps PRIVATE ${PROJECT_SOURCE_DIR}/apps/shard_plan.cc
               ${PROJECT_SOURCE_DIR}/apps/benchmark_results.cc
               ${PROJECT_SOURCE_DIR}/apps/calib_check_verdict.cc
               ${PROJECT_SOURCE_DIR}/apps/child_processes.cc
               ${PROJECT_SOURCE_DIR}/apps/mode_argument.cc
               ${PROJECT_SOURCE_DIR}/apps/sequence_runner.cc)
