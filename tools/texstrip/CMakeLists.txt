# SPDX-License-Identifier: Apache-2.0
# Copyright the mipkit authors
mip_tool(texstrip)
