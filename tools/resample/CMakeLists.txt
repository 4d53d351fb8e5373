mip_tool(resample)
