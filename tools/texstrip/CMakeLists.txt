# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
mip_tool(texstrip)
# Texture files are read tile by tile, and labels drawn, through OpenImageIO.
target_link_libraries(texstrip PRIVATE mip::mip_strip)
