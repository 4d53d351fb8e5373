# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors

# The shipped OCIO config is compiled into the library so a tool never has to find
# data files at run time; data/ocio/config.ocio stays the one source of it.
set(MIP_OCIO_CONFIG ${PROJECT_SOURCE_DIR}/data/ocio/config.ocio)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${MIP_OCIO_CONFIG})
file(READ ${MIP_OCIO_CONFIG} MIP_OCIO_CONFIG_TEXT)
configure_file(src/color/builtin_config.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp @ONLY)
configure_file(include/mip/version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/mip/version.h @ONLY)

# Sources by layer, bottom first (libmip/README.md): core, color, resample, io,
# texture, jobs, strip. The core: no OpenImageIO at link time (a program linked to Debian's
# libOpenImageIO spends 0.25 s in the dynamic loader before main). TIFF, PNG
# and OpenEXR are read and written with their codecs directly; everything else
# goes through the module mip_oiio, loaded on first use (src/io/oiio_backend.h).
add_library(mip
  src/core/error.cpp
  src/core/wrap.cpp
  src/core/filter.cpp
  src/core/parallel.cpp
  src/core/pixel_type.cpp
  src/core/image.cpp
  src/core/json.cpp
  src/core/temp_file.cpp
  src/core/hash.cpp
  src/core/nonfinite.cpp
  src/core/text_file.cpp
  src/core/timing.cpp
  src/core/choice.cpp
  src/core/names.cpp
  src/color/srgb.cpp
  src/color/color_kernels.cpp
  src/color/color_config.cpp
  src/color/color_transfer.cpp
  src/color/alpha_range.cpp
  src/resample/axis_weights.cpp
  src/resample/passes.cpp
  src/resample/resample.cpp
  src/resample/row_kernels.cpp
  src/io/read_image.cpp
  src/io/read_stored.cpp
  src/io/write_image.cpp
  src/io/row_decoder.cpp
  src/io/decode_linear.cpp
  src/io/memory_cap.cpp
  src/io/oiio_backend.cpp
  src/io/stored_bands.cpp
  src/io/tiff_tags.cpp
  src/io/tiff_deflate.cpp
  src/io/tile_queue.cpp
  src/io/tiff_image_writer.cpp
  src/io/tiff_reader.cpp
  src/io/png_reader.cpp
  src/io/jpeg_reader.cpp
  src/io/tga_reader.cpp
  src/io/bmp_reader.cpp
  src/io/psd_reader.cpp
  src/io/hdr_reader.cpp
  src/io/png_writer.cpp
  src/io/exr_image_writer.cpp
  src/io/exr_header_check.cpp
  src/io/exr_reader.cpp
  src/io/stored_extent.cpp
  src/texture/pyramid.cpp
  src/texture/channel_sums.cpp
  src/texture/texture_writer.cpp
  src/texture/encoded_texture.cpp
  src/texture/texture_file.cpp
  src/texture/texture_container.cpp
  src/texture/block_levels.cpp
  src/texture/dds_container.cpp
  src/texture/ktx2_container.cpp
  src/texture/block_texture.cpp
  src/texture/tiff_container.cpp
  src/texture/exr_container.cpp
  src/texture/memory.cpp
  src/texture/touched_report.cpp
  src/texture/alpha_coverage.cpp
  src/texture/normal_map.cpp
  src/texture/bump_slopes.cpp
  src/texture/latlong.cpp
  src/texture/highlights.cpp
  src/texture/udim.cpp
  src/texture/sharpen.cpp
  src/texture/detect.cpp
  src/jobs/job_options.cpp
  src/jobs/level0_source.cpp
  src/jobs/level0_pass.cpp
  src/jobs/prepare_stored.cpp
  src/jobs/prepare_whole.cpp
  src/jobs/option_table.cpp
  src/jobs/resize_options.cpp
  src/jobs/texture_job.cpp
  src/jobs/texture_options.cpp
  src/jobs/make_texture.cpp
  src/jobs/batch.cpp
  src/jobs/udim_set.cpp
  src/jobs/resize.cpp
  src/jobs/compare.cpp
  src/block/bc1.cpp
  src/block/bc4.cpp
  src/block/block_format.cpp
  src/block/bc6h.cpp
  src/block/bc7.cpp
  src/block/bc7_bits.cpp
  src/block/bc7_fit.cpp
  src/block/bc7_ranking.cpp
  src/block/astc.cpp
  src/strip/sampler.cpp
  src/strip/sample_pattern.cpp
  src/strip/checker.cpp
  src/strip/checker_cells.cpp
  src/strip/plane_view.cpp
  src/strip/footprints.cpp
  src/strip/line_coverage.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/builtin_config.cpp)
add_library(mip::mip ALIAS mip)
target_include_directories(mip PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_include_directories(mip PRIVATE src)
# Not even OpenImageIO_Util: its static initialisers cost a process 20 ms and
# 6,000 page faults (content digests are xxHash's XXH3).
target_link_libraries(mip PUBLIC nlohmann_json::nlohmann_json PRIVATE PkgConfig::XXHASH PkgConfig::NETTLE PkgConfig::TURBOJPEG PkgConfig::ZSTD astcenc::astcenc OpenColorIO::OpenColorIO
                      TIFF::TIFF PNG::PNG PkgConfig::DEFLATE OpenEXR::OpenEXR OpenEXR::OpenEXRCore Threads::Threads ${CMAKE_DL_LIBS}
                      $<BUILD_INTERFACE:mip_warnings>)
# Its headers are C++20: so must be every user's compilation.
target_compile_features(mip PUBLIC cxx_std_20)
set_target_properties(mip PROPERTIES EXPORT_NAME mip POSITION_INDEPENDENT_CODE ON)

# The OpenImageIO backend, a module dlopen()ed by the core: found beside an
# installed program, else in this build tree, else under the install prefix.
add_library(mip_oiio MODULE src/io/oiio_module.cpp)
target_include_directories(mip_oiio PRIVATE src)
target_link_libraries(mip_oiio PRIVATE mip OpenImageIO::OpenImageIO mip_warnings)
set_target_properties(mip_oiio PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
set(MIP_OIIO_MODULE_INSTALL_DIR ${CMAKE_INSTALL_LIBDIR}/mipkit)
file(RELATIVE_PATH MIP_OIIO_MODULE_FROM_BINDIR ${CMAKE_INSTALL_FULL_BINDIR}
     ${CMAKE_INSTALL_FULL_LIBDIR}/mipkit/mip_oiio.so)
set_source_files_properties(src/io/oiio_backend.cpp PROPERTIES COMPILE_DEFINITIONS
  "MIP_OIIO_MODULE_BUILD_PATH=\"${CMAKE_CURRENT_BINARY_DIR}/mip_oiio.so\";MIP_OIIO_MODULE_INSTALL_PATH=\"${CMAKE_INSTALL_FULL_LIBDIR}/mipkit/mip_oiio.so\";MIP_OIIO_MODULE_FROM_BINDIR=\"${MIP_OIIO_MODULE_FROM_BINDIR}\"")
install(TARGETS mip_oiio LIBRARY DESTINATION ${MIP_OIIO_MODULE_INSTALL_DIR})

# texstrip's pieces that read texture files tile by tile and label images
# through OpenImageIO directly.
add_library(mip_strip
  src/strip/tile_cache.cpp
  src/strip/sampler_tiles.cpp
  src/strip/oiio_lookup.cpp
  src/strip/convergence.cpp
  src/strip/strip.cpp
  src/strip/strip_bands.cpp
  src/strip/footprint_scene.cpp
  src/strip/strip_report.cpp
  src/strip/strip_plot.cpp)
add_library(mip::mip_strip ALIAS mip_strip)
target_include_directories(mip_strip PRIVATE src)
target_link_libraries(mip_strip PUBLIC mip PRIVATE OpenImageIO::OpenImageIO Threads::Threads
                      $<BUILD_INTERFACE:mip_warnings>)
target_compile_features(mip_strip PUBLIC cxx_std_20)
set_target_properties(mip_strip PROPERTIES EXPORT_NAME mip_strip POSITION_INDEPENDENT_CODE ON)

include(CMakePackageConfigHelpers)
install(TARGETS mip mip_strip EXPORT mipkitTargets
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
# For builds that do not use CMake: pkg-config --cflags --libs --static mipkit.
file(RELATIVE_PATH MIP_PC_TO_PREFIX ${CMAKE_INSTALL_FULL_LIBDIR}/pkgconfig ${CMAKE_INSTALL_PREFIX})
configure_file(${PROJECT_SOURCE_DIR}/cmake/mipkit.pc.in ${CMAKE_CURRENT_BINARY_DIR}/mipkit.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/mipkit.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)
install(FILES ${MIP_OCIO_CONFIG} DESTINATION ${CMAKE_INSTALL_DATADIR}/mipkit/ocio)
