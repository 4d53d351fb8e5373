# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
#
# One fuzz target per parser and per pipeline (tests/fuzz/README.md). With
# MIP_FUZZ (clang) each is a libFuzzer binary; without, each is linked with
# replay_main.cpp, and ctest replays the committed corpus and regression inputs
# through it on every build.
set(MIP_FUZZ_TARGETS png tiff exr jpeg raster dds ktx2 truncation oiio texture json job resample)

add_library(mip_fuzz_util STATIC fuzz_util.cpp read_every_way.cpp read_blocks.cpp)
# The readers and jobs are fuzzed through their internal entry points too
# (stored, lazy and background reads): libmip/src holds their headers.
target_include_directories(mip_fuzz_util PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${PROJECT_SOURCE_DIR}/libmip/src)
target_link_libraries(mip_fuzz_util PUBLIC mip::mip mip::mip_strip mip_warnings)

foreach(target IN LISTS MIP_FUZZ_TARGETS)
  set(name fuzz_${target})
  if(MIP_FUZZ)
    add_executable(${name} ${name}.cpp)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
    set(replay_args -runs=0)
  else()
    add_executable(${name} ${name}.cpp replay_main.cpp)
    set(replay_args)
  endif()
  target_link_libraries(${name} PRIVATE mip_fuzz_util)
  add_dependencies(${name} mip_oiio)  # loaded at run time
  set(corpus ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${target})
  set(regressions ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${target})
  set(dirs)
  foreach(dir IN ITEMS ${corpus} ${regressions})
    if(EXISTS ${dir})
      list(APPEND dirs ${dir})
    endif()
  endforeach()
  if(dirs)
    add_test(NAME fuzz_replay_${target} COMMAND ${name} ${replay_args} ${dirs})
    set_tests_properties(fuzz_replay_${target} PROPERTIES TIMEOUT 600)
  endif()
endforeach()
