# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
add_subdirectory(mkmip)
add_subdirectory(mipmem)
