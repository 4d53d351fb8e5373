# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors

# A tool is tools/NAME/main.cpp, linked to libmip, CLI11 and tools/common.
function(mip_tool name)
  add_executable(${name} main.cpp)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
  target_link_libraries(${name} PRIVATE mip::mip CLI11::CLI11 mip_warnings)
  add_dependencies(${name} mip_oiio)  # loaded at run time
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

add_subdirectory(mkmip)
add_subdirectory(mipmem)
add_subdirectory(resample)
add_subdirectory(texstrip)
