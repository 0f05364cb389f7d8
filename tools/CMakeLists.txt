# The ar3 command-line program: declares the options (CLI11), calls the public
# API (jobs/*.h) and writes its JSON reports with nlohmann-json. Both are
# header-only Debian packages (libcli11-dev, nlohmann-json3-dev).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(ar3 ar3.cpp)
target_link_libraries(ar3 PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS ar3 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
