# The ar3 command-line program: declares the options (CLI11), calls the public
# API (jobs/*.h) and writes its JSON reports with nlohmann-json. Both are
# header-only Debian packages (libcli11-dev, nlohmann-json3-dev).
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
add_executable(ar3 ar3.cpp)
target_link_libraries(ar3 PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags CLI11::CLI11
                      nlohmann_json::nlohmann_json)
install(TARGETS ar3 RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# ar3-mpi: the partitioned driver's parts on MPI ranks (AR3_WITH_MPI, doc/parallel.md).
if(AR3_HAVE_MPI)
  add_executable(ar3-mpi ar3_mpi.cpp)
  target_link_libraries(ar3-mpi PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags MPI::MPI_CXX)
  install(TARGETS ar3-mpi RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()
