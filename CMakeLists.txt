# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
cmake_minimum_required(VERSION 3.22)
project(mipkit VERSION 0.2.0 LANGUAGES CXX
        DESCRIPTION "Texture preparation and testing: filters, resampling, MIP-mapped textures")

if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(MIP_TOP_LEVEL ON)
else()
  set(MIP_TOP_LEVEL OFF)
endif()
option(MIP_BUILD_TOOLS "Build the mipkit command-line tools" ${MIP_TOP_LEVEL})
option(MIP_BUILD_TESTS "Build the mipkit tests" ${MIP_TOP_LEVEL})
option(MIP_BUILD_BENCH "Build bench/limits and, with libbenchmark-dev, the micro-benchmarks" ${MIP_TOP_LEVEL})
option(MIP_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(MIP_BUILD_PYTHON "Build the Python module mipkit._core (nanobind; pip install . turns it on)" OFF)
option(MIP_FUZZ "Build the tests/fuzz targets as libFuzzer binaries (clang; ASan and UBSan on everything)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
# ISO C++ (no GNU extensions): GCC then keeps -ffp-contract=off, so results do not
# depend on whether the compiler fuses multiply-adds.
set(CMAKE_CXX_EXTENSIONS OFF)

include(GNUInstallDirs)

find_package(OpenImageIO CONFIG REQUIRED)
# Debian 12's OpenImageIO target lists /usr/include/opencv4 among its include
# directories although nothing of OpenCV is needed to use it; drop directories
# that do not exist rather than make every user install OpenCV's headers.
include(cmake/DropMissingIncludes.cmake)
mip_drop_missing_includes(OpenImageIO::OpenImageIO)
# Debian 12 installs OpenColorIOConfig.cmake in /usr/share/cmake, outside the default search.
find_package(OpenColorIO CONFIG REQUIRED HINTS /usr/share/cmake)
# Found there, its computed prefix is "/" and it lists a non-existent "/include".
mip_drop_missing_includes(OpenColorIO::OpenColorIO)
find_package(Threads REQUIRED)
# Tiled TIFF textures are written with libtiff and libdeflate directly, so tiles
# compress in parallel (OIIO's writer compresses them one at a time).
find_package(TIFF REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(DEFLATE REQUIRED IMPORTED_TARGET GLOBAL libdeflate)
# Content digests (mip/hash.h).
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET GLOBAL libxxhash)
# oiio:SHA-1, the key OpenImageIO's TextureSystem shares identical textures by.
pkg_check_modules(NETTLE REQUIRED IMPORTED_TARGET GLOBAL nettle)
# JPEG read directly (io/jpeg_reader.h; Targa, BMP, PSD and Radiance HDR by
# mipkit's own decoders, io/raster_readers.h).
pkg_check_modules(TURBOJPEG REQUIRED IMPORTED_TARGET GLOBAL libturbojpeg)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET GLOBAL libzstd)
find_package(astcenc REQUIRED)
# mip/json.h: machine-readable outputs (ordered_json keeps key order).
find_package(nlohmann_json 3 CONFIG REQUIRED)
# OpenEXR textures are written with OpenEXR directly, a band of tiles per call,
# so OpenEXR compresses them in parallel (OIIO hands it one tile at a time).
find_package(OpenEXR CONFIG REQUIRED)
# PNG inputs are read with libpng directly (libmip/src/internal/png_reader.h).
find_package(PNG REQUIRED)

add_library(mip_warnings INTERFACE)
target_compile_options(mip_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow
                       -Wconversion -Wno-sign-conversion -Wswitch-enum
                       # GCC 12 reports std::string concatenation falsely (GCC bug 105329).
                       $<$<CXX_COMPILER_ID:GNU>:-Wno-restrict>)
if(MIP_SANITIZE)
  target_compile_options(mip_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(mip_warnings INTERFACE -fsanitize=address,undefined)
endif()

if(MIP_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "MIP_FUZZ needs clang: CXX=clang++-14 (Debian clang-14, libclang-rt-14-dev)")
  endif()
  # Coverage for libFuzzer and the sanitizers on every target, libmip first.
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(libmip)

if(MIP_BUILD_TOOLS)
  find_package(CLI11 CONFIG REQUIRED)
  add_subdirectory(tools)
  install(DIRECTORY man/ DESTINATION ${CMAKE_INSTALL_MANDIR}/man1 FILES_MATCHING PATTERN "*.1")
endif()

if(MIP_BUILD_PYTHON)
  add_subdirectory(python)
endif()

if(MIP_BUILD_BENCH)
  add_subdirectory(bench/limits)
  find_package(benchmark CONFIG QUIET)
  if(benchmark_FOUND)
    add_subdirectory(bench/micro)
  else()
    message(STATUS "libbenchmark-dev not found: micro-benchmarks not built")
  endif()
endif()

if(MIP_BUILD_TESTS)
  enable_testing()
  find_package(GTest CONFIG REQUIRED)
  add_subdirectory(tests)
endif()
