add_executable(mkmip main.cpp)
target_link_libraries(mkmip PRIVATE mip::mip CLI11::CLI11 mip_warnings)
install(TARGETS mkmip RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
