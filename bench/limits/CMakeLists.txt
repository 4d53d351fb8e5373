# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
# The limit of a job on this machine, in parts: start-up of a program linked like
# mkmip, decoding the input, compressing and writing the output's tiles.
add_executable(mip_limits limits.cpp)
target_link_libraries(mip_limits PRIVATE mip::mip TIFF::TIFF mip_warnings)
add_dependencies(mip_limits mip_oiio)
