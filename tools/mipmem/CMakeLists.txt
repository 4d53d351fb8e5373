mip_tool(mipmem)
