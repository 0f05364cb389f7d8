# The ar3 command-line program: parses options and calls the public API.
add_executable(ar3 ar3.cpp)
target_link_libraries(ar3 PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
install(TARGETS ar3 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
