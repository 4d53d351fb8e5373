add_executable(mipmem main.cpp)
target_link_libraries(mipmem PRIVATE mip::mip CLI11::CLI11 mip_warnings)
install(TARGETS mipmem RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
