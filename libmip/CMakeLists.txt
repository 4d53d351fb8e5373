# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors

# The shipped OCIO config is compiled into the library so a tool never has to find
# data files at run time; data/ocio/config.ocio stays the one source of it.
set(MIP_OCIO_CONFIG ${PROJECT_SOURCE_DIR}/data/ocio/config.ocio)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MIP_OCIO_CONFIG})
file(READ ${MIP_OCIO_CONFIG} MIP_OCIO_CONFIG_TEXT)
configure_file(src/builtin_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp @ONLY)
configure_file(include/mip/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/mip/version.h @ONLY)

add_library(mip
  src/error.cpp
  src/wrap.cpp
  src/filter.cpp
  src/parallel.cpp
  src/pixel_type.cpp
  src/image.cpp
  src/axis_weights.cpp
  src/resample.cpp
  src/color.cpp
  src/pyramid.cpp
  src/image_io.cpp
  src/texture_writer.cpp
  src/make_texture.cpp
  src/memory.cpp
  src/json.cpp
  src/temp_file.cpp
  src/hash.cpp
  src/nonfinite.cpp
  src/alpha_coverage.cpp
  src/normal_map.cpp
  src/detect.cpp
  src/sampler.cpp
  src/tile_cache.cpp
  src/checker.cpp
  src/plane_view.cpp
  src/line_coverage.cpp
  src/strip.cpp
  src/text_file.cpp
  src/strip_report.cpp
  src/tiff_writer.cpp
  src/exr_writer.cpp
  src/exr_reader.cpp
  src/tiff_strips.cpp
  src/resize.cpp
  src/compare.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp)
add_library(mip::mip ALIAS mip)
target_include_directories(mip PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(mip PRIVATE src)
target_link_libraries(mip PRIVATE OpenImageIO::OpenImageIO OpenColorIO::OpenColorIO
                      TIFF::TIFF PkgConfig::DEFLATE OpenEXR::OpenEXR Threads::Threads $<BUILD_INTERFACE:mip_warnings>)
set_target_properties(mip PROPERTIES EXPORT_NAME mip POSITION_INDEPENDENT_CODE ON)

include(CMakePackageConfigHelpers)
install(TARGETS mip EXPORT mipkitTargets
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/mip DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.h")
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/include/mip/version.h
        DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/mip)
install(EXPORT mipkitTargets NAMESPACE mip:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipkit)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/mipkitConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/mipkitConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipkit)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/mipkitConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mipkitConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/mipkitConfigVersion.cmake
              ${PROJECT_SOURCE_DIR}/cmake/DropMissingIncludes.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/mipkit)
install(FILES ${MIP_OCIO_CONFIG} DESTINATION ${CMAKE_INSTALL_DATADIR}/mipkit/ocio)
