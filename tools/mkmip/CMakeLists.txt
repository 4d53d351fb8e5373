mip_tool(mkmip)
