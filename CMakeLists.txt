cmake_minimum_required(VERSION 3.16)
project(stereovo VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(STEREOVO_BUILD_TESTS "Build the unit and integration tests" ON)
option(STEREOVO_BUILD_BENCHMARKS "Build the Google Benchmark micro-benchmarks" ON)
option(STEREOVO_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(STEREOVO_WERROR "Treat warnings as errors" OFF)
option(STEREOVO_BUILD_FUZZERS "Build the libFuzzer targets in tests/fuzz (clang only)" OFF)

add_compile_options(-Wall -Wextra)
if(STEREOVO_WERROR)
  add_compile_options(-Werror)
endif()
if(STEREOVO_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
# No imgcodecs: images are read and written through libpng and libjpeg-turbo (below) and a
# small PGM/PPM reader, which keeps opencv_imgcodecs and the many libraries it loads out of the
# process start-up. Only the tests and benchmarks link it, to check the project's decoding
# against it.
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc features2d calib3d video)
# flann comes in as a dependency of features2d.
set(STEREOVO_OPENCV_LIBS opencv_core opencv_imgproc opencv_features2d opencv_calib3d opencv_video)
find_package(Ceres 2.0 REQUIRED)
find_package(Threads REQUIRED)
# Report files (run --report, eval --json, ...) are written with nlohmann's JSON library; it is
# header-only and in core/eval's public headers, so the installed package asks for it too.
find_package(nlohmann_json 3 REQUIRED)
# Kalibr's camchain.yaml is plain YAML with block sequences that cv::FileStorage's parser
# rejects; yaml-cpp reads the calibration files (core/io/calibration_yaml.h).
find_package(yaml-cpp 0.6 REQUIRED)
# The command line's flags are parsed by CLI11 (header-only; only apps/main.cc includes it).
find_package(CLI11 2 REQUIRED)
include(cmake/stereovoImageCodecs.cmake)
if(NOT STEREOVO_IMAGE_CODECS_FOUND)
  message(FATAL_ERROR "not found: ${STEREOVO_IMAGE_CODECS_MISSING} (scripts/setup.sh installs "
                      "libpng-dev, pkg-config and libturbojpeg0-dev)")
endif()

include(GNUInstallDirs)
set(STEREOVO_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/stereovo)

# One library per folder; the public headers live beside the sources.
function(stereovo_library name folder)
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.cc)
  file(GLOB hdrs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/*.h)
  add_library(${name} ${srcs} ${hdrs})
  add_library(stereovo::${name} ALIAS ${name})
  target_include_directories(${name} PUBLIC
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/stereovo>)
  install(FILES ${hdrs} DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stereovo/${folder})
  install(TARGETS ${name} EXPORT stereovoTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
    LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
endfunction()

# core/ is one library per concern; stereovo_core gathers them for users of the installed
# package. The frontend and the backend link only what they use (no image codecs, no readers);
# the synthetic world (synth/) is a library of its own that only the command line, the tests
# and the benchmarks link.
stereovo_library(stereovo_util core/util)
target_link_libraries(stereovo_util PUBLIC Threads::Threads)

stereovo_library(stereovo_geometry core/geometry)
target_link_libraries(stereovo_geometry PUBLIC stereovo_util Eigen3::Eigen)

# One stereo pair in memory (core/frame, header only): what the readers produce and the
# frontend consumes, so that the frontend needs none of the readers.
add_library(stereovo_frame INTERFACE)
add_library(stereovo::stereovo_frame ALIAS stereovo_frame)
target_include_directories(stereovo_frame INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}/stereovo>)
target_include_directories(stereovo_frame SYSTEM INTERFACE ${OpenCV_INCLUDE_DIRS})
target_link_libraries(stereovo_frame INTERFACE opencv_core)
install(FILES core/frame/stereo_frame.h DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/stereovo/core/frame)
install(TARGETS stereovo_frame EXPORT stereovoTargets)

# The configuration files' reader and the text parsing every reader uses (core/config).
stereovo_library(stereovo_config core/config)
target_link_libraries(stereovo_config PUBLIC stereovo_util opencv_core)
target_include_directories(stereovo_config SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

stereovo_library(stereovo_io core/io)
target_link_libraries(stereovo_io PUBLIC stereovo_geometry stereovo_frame stereovo_config
                      ${STEREOVO_OPENCV_LIBS} yaml-cpp
                      PRIVATE PNG::PNG PkgConfig::STEREOVO_TURBOJPEG)
target_include_directories(stereovo_io SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})

stereovo_library(stereovo_eval core/eval)
target_link_libraries(stereovo_eval PUBLIC stereovo_io nlohmann_json::nlohmann_json)

add_library(stereovo_core INTERFACE)
add_library(stereovo::stereovo_core ALIAS stereovo_core)
target_link_libraries(stereovo_core INTERFACE stereovo_util stereovo_geometry stereovo_frame
                      stereovo_config stereovo_io stereovo_eval)
install(TARGETS stereovo_core EXPORT stereovoTargets)

stereovo_library(stereovo_synth synth)
target_link_libraries(stereovo_synth PUBLIC stereovo_io)

stereovo_library(stereovo_frontend frontend)
target_link_libraries(stereovo_frontend PUBLIC stereovo_geometry stereovo_frame
                      ${STEREOVO_OPENCV_LIBS})

# What calib-check measures on the frontend's matches (row offsets, disparity statistics).
stereovo_library(stereovo_diagnostics frontend/diagnostics)
target_link_libraries(stereovo_diagnostics PUBLIC stereovo_frontend)

stereovo_library(stereovo_backend backend)
target_link_libraries(stereovo_backend PUBLIC stereovo_frontend stereovo_config Ceres::ceres)

file(GLOB app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/apps/*.cc)
add_executable(stereovo ${app_srcs})
target_link_libraries(stereovo PRIVATE stereovo_backend stereovo_diagnostics stereovo_eval
                      stereovo_synth CLI11::CLI11)
install(TARGETS stereovo RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Installable CMake package: find_package(stereovo) gives stereovo::stereovo_core (util,
# geometry, frame, config, io, eval), stereovo::stereovo_synth, stereovo::stereovo_frontend,
# stereovo::stereovo_diagnostics and stereovo::stereovo_backend.
include(CMakePackageConfigHelpers)
install(EXPORT stereovoTargets NAMESPACE stereovo:: DESTINATION ${STEREOVO_INSTALL_CMAKEDIR})
configure_package_config_file(cmake/stereovoConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/stereovoConfig.cmake
  INSTALL_DESTINATION ${STEREOVO_INSTALL_CMAKEDIR})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/stereovoConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/stereovoConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/stereovoConfigVersion.cmake
  ${CMAKE_CURRENT_SOURCE_DIR}/cmake/stereovoImageCodecs.cmake
  DESTINATION ${STEREOVO_INSTALL_CMAKEDIR})

if(STEREOVO_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(STEREOVO_BUILD_BENCHMARKS)
  find_package(benchmark QUIET)
  if(benchmark_FOUND)
    add_subdirectory(tests/bench)
  endif()
endif()
if(STEREOVO_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
