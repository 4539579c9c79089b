# The image codec libraries of stereovo_io: libpng 1.6 as PNG::PNG (CMake's FindPNG) and
# libjpeg-turbo's TurboJPEG API as PkgConfig::STEREOVO_TURBOJPEG (pkg-config module
# libturbojpeg). Included by the project and by the installed stereovoConfig.cmake: the exported
# static stereovo_io names both targets in its link interface. Sets STEREOVO_IMAGE_CODECS_FOUND,
# and STEREOVO_IMAGE_CODECS_MISSING to what was not found.
set(STEREOVO_IMAGE_CODECS_MISSING "")
if(NOT TARGET PNG::PNG)
  find_package(PNG 1.6 QUIET)
endif()
if(NOT TARGET PNG::PNG)
  list(APPEND STEREOVO_IMAGE_CODECS_MISSING "libpng 1.6")
endif()
if(NOT TARGET PkgConfig::STEREOVO_TURBOJPEG)
  find_package(PkgConfig QUIET)
  if(PKG_CONFIG_FOUND)
    pkg_check_modules(STEREOVO_TURBOJPEG QUIET IMPORTED_TARGET libturbojpeg)
  endif()
endif()
if(NOT TARGET PkgConfig::STEREOVO_TURBOJPEG)
  list(APPEND STEREOVO_IMAGE_CODECS_MISSING "TurboJPEG (pkg-config module libturbojpeg)")
endif()
if(STEREOVO_IMAGE_CODECS_MISSING)
  set(STEREOVO_IMAGE_CODECS_FOUND FALSE)
  string(JOIN ", " STEREOVO_IMAGE_CODECS_MISSING ${STEREOVO_IMAGE_CODECS_MISSING})
else()
  set(STEREOVO_IMAGE_CODECS_FOUND TRUE)
endif()
