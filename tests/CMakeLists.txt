# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
# One file per concept, in the folders of libmip's layers.
add_executable(mip_tests
  reference.cpp
  core/test_filter.cpp
  core/test_hash.cpp
  core/test_json.cpp
  core/test_nonfinite.cpp
  core/test_parallel.cpp
  core/test_timing.cpp
  core/test_choice.cpp
  core/test_names.cpp
  resample/test_axis_weights.cpp
  resample/test_resample.cpp
  color/test_color.cpp
  io/test_direct_read.cpp
  io/test_memory_cap.cpp
  io/test_raster_readers.cpp
  io/test_stderr_untouched.cpp
  texture/test_alpha.cpp
  texture/test_detect.cpp
  texture/test_memory.cpp
  texture/test_normal_map.cpp
  texture/test_bump_slopes.cpp
  texture/test_latlong.cpp
  texture/test_highlights.cpp
  texture/test_udim.cpp
  texture/test_pyramid.cpp
  texture/test_texture_writer.cpp
  texture/test_block_containers.cpp
  jobs/test_clamping.cpp
  jobs/test_batch.cpp
  jobs/test_make_texture.cpp
  jobs/test_udim_set.cpp
  jobs/test_maketx_options.cpp
  jobs/test_nan_policy.cpp
  jobs/test_resize.cpp
  jobs/test_streaming.cpp
  jobs/test_option_tables.cpp
  jobs/test_update.cpp
  strip/test_sampler.cpp
  strip/test_footprints.cpp
  strip/test_strip.cpp
  strip/test_sample_pattern.cpp
  block/test_bc.cpp
  block/test_bc6h.cpp
  block/test_bc7_fit.cpp
  block/test_bc7_ranking.cpp)
target_compile_definitions(mip_tests PRIVATE
  MIP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  MIP_TEST_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
# White-box tests of internal pieces (the direct readers, the OIIO module) see libmip/src;
# every test sees the shared helpers here (test_util.h, reference.h, job_util.h).
target_include_directories(mip_tests PRIVATE ${PROJECT_SOURCE_DIR}/libmip/src ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mip_tests PRIVATE mip::mip mip::mip_strip GTest::gtest_main OpenImageIO::OpenImageIO
                      TIFF::TIFF PNG::PNG OpenEXR::OpenEXR PkgConfig::TURBOJPEG ${CMAKE_DL_LIBS} mip_warnings)
add_dependencies(mip_tests mip_oiio)  # loaded at run time
include(GoogleTest)
gtest_discover_tests(mip_tests DISCOVERY_TIMEOUT 60)

if(MIP_BUILD_TOOLS)
  # The command lines, as a user runs them.
  set(MIP_TOOLS mkmip mipmem resample texstrip)
  foreach(tool IN LISTS MIP_TOOLS)
    add_test(NAME ${tool}_help COMMAND ${tool} --help)
    set_tests_properties(${tool}_help PROPERTIES PASS_REGULAR_EXPRESSION "Usage: ${tool} ")
    add_test(NAME ${tool}_version COMMAND ${tool} --version)
    set_tests_properties(${tool}_version PROPERTIES
                         PASS_REGULAR_EXPRESSION "^${tool} \\(mipkit\\) ${PROJECT_VERSION}")
    add_test(NAME ${tool}_man COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man_check.sh
             ${PROJECT_SOURCE_DIR}/man $<TARGET_FILE:${tool}>)
  endforeach()
  add_test(NAME mkmip_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mkmip_cli_test.sh $<TARGET_FILE:mkmip>
           ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/mkmip_cli)
  add_test(NAME mipmem_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/mipmem_cli_test.sh $<TARGET_FILE:mipmem>
           $<TARGET_FILE:mkmip> ${PROJECT_SOURCE_DIR}/data ${PROJECT_SOURCE_DIR}/man
           ${CMAKE_CURRENT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/mipmem_cli)
  add_test(NAME texstrip_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/texstrip_cli_test.sh $<TARGET_FILE:texstrip>
           $<TARGET_FILE:mkmip> $<TARGET_FILE:mipmem> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/texstrip_cli)
  # texstrip's oiio-* rows against OpenImageIO's own Python TextureSystem
  # (Debian's python3-openimageio, for /usr/bin/python3).
  add_test(NAME texstrip_oiio COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/oiio_texture_check.py $<TARGET_FILE:texstrip>
           $<TARGET_FILE:mkmip> ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/texstrip_oiio)
  add_test(NAME resample_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/resample_cli_test.sh $<TARGET_FILE:resample>
           ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/resample_cli)
  # Every committed fuzz input through every tool: the error contract on hostile files.
  add_test(NAME corpus_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/corpus_cli_test.sh
           ${CMAKE_CURRENT_SOURCE_DIR}/fuzz ${CMAKE_CURRENT_BINARY_DIR}/corpus_cli $<TARGET_FILE:mkmip>
           $<TARGET_FILE:resample> $<TARGET_FILE:mipmem> $<TARGET_FILE:texstrip>)
  set_tests_properties(corpus_cli PROPERTIES TIMEOUT 1800)
  add_test(NAME truncation_cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/truncation_cli_test.sh
           ${CMAKE_CURRENT_BINARY_DIR}/truncation_cli $<TARGET_FILE:mkmip> $<TARGET_FILE:resample>
           $<TARGET_FILE:mipmem> $<TARGET_FILE:texstrip>)
  set_tests_properties(truncation_cli PROPERTIES TIMEOUT 1200)
endif()

# An installed mipkit, used as a user's project uses it.
add_test(NAME consumer COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/consumer_test.sh ${PROJECT_BINARY_DIR}
         ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/consumer)
set_tests_properties(consumer PROPERTIES TIMEOUT 300)

# Layers include only themselves and the layers below (libmip/README.md).
add_test(NAME layers COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/layers_check.sh ${PROJECT_SOURCE_DIR}/libmip)

# The fuzz targets' corpora and regression inputs, replayed (tests/fuzz/README.md).
add_subdirectory(fuzz)
