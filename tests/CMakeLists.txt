# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
add_executable(mip_tests
  reference.cpp
  test_filter.cpp
  test_axis_weights.cpp
  test_resample.cpp
  test_color.cpp
  test_pyramid.cpp
  test_texture_writer.cpp
  test_make_texture.cpp)
target_compile_definitions(mip_tests PRIVATE
  MIP_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
  MIP_TEST_SCRATCH_DIR="${CMAKE_CURRENT_BINARY_DIR}/scratch")
target_link_libraries(mip_tests PRIVATE mip::mip GTest::gtest_main OpenImageIO::OpenImageIO mip_warnings)
include(GoogleTest)
gtest_discover_tests(mip_tests DISCOVERY_TIMEOUT 60)

if(MIP_BUILD_TOOLS)
  # The command line, as a user runs it.
  add_test(NAME cli COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/cli_test.sh $<TARGET_FILE:mkmip>
           ${PROJECT_SOURCE_DIR}/data ${CMAKE_CURRENT_BINARY_DIR}/cli_scratch)
  add_test(NAME mkmip_help COMMAND mkmip --help)
  set_tests_properties(mkmip_help PROPERTIES PASS_REGULAR_EXPRESSION "--filter.*lanczos3.*--colorspace")
  add_test(NAME mkmip_version COMMAND mkmip --version)
  set_tests_properties(mkmip_version PROPERTIES PASS_REGULAR_EXPRESSION "^mkmip \\(mipkit\\) ${PROJECT_VERSION}")
  add_test(NAME man_pages COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/man_check.sh ${PROJECT_SOURCE_DIR}/man
           $<TARGET_FILE:mkmip>)
endif()
