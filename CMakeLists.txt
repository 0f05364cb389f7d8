cmake_minimum_required(VERSION 3.20)
project(Anisotropic_remeshing_3 VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(AR3_BUILD_TESTS "Build the tests" ON)
option(AR3_BUILD_TOOLS "Build the ar3 program" ON)
option(AR3_BUILD_EXAMPLES "Build the examples" ON)
option(AR3_BUILD_BENCHMARKS "Build the benchmarks" OFF)
option(AR3_SANITIZE "Build with -fsanitize=address,undefined" OFF)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(CGAL REQUIRED)
find_package(Threads REQUIRED)
# The reports' JSON (statistics_json(), adapt_report_json(), ...): nlohmann-json,
# header-only (Debian nlohmann-json3-dev).
find_package(nlohmann_json 3 REQUIRED)

# OpenCASCADE (Debian's libocct-* packages): STEP, IGES and BRep models as the
# true geometry (geometry/cad_geometry_3.h). Optional: ON by default when the
# packages are found; without it the library builds and tests, and
# `--geometry MODEL.step` says it was built without OpenCASCADE.
find_package(OpenCASCADE QUIET)
option(AR3_WITH_OCCT "Read CAD models (STEP, IGES, BRep) through OpenCASCADE" ${OpenCASCADE_FOUND})
set(AR3_HAVE_OCCT OFF)
if(AR3_WITH_OCCT)
  if(NOT OpenCASCADE_FOUND)
    message(FATAL_ERROR "AR3_WITH_OCCT is ON but OpenCASCADE was not found: install libocct-modeling-algorithms-dev "
                        "and libocct-data-exchange-dev (scripts/install-deps.sh) or configure with -DAR3_WITH_OCCT=OFF")
  endif()
  set(AR3_HAVE_OCCT ON)
  # Only the toolkits cad_geometry_3.h uses (OCCT's own dependencies come along).
  add_library(ar3_occt INTERFACE)
  target_include_directories(ar3_occt SYSTEM INTERFACE ${OpenCASCADE_INCLUDE_DIR})
  target_link_libraries(ar3_occt INTERFACE TKernel TKMath TKG2d TKG3d TKGeomBase TKBRep TKTopAlgo TKGeomAlgo
                        TKShHealing TKXSBase TKSTEP TKIGES)
  target_compile_definitions(ar3_occt INTERFACE AR3_HAVE_OCCT)
  message(STATUS "OpenCASCADE ${OpenCASCADE_VERSION}: CAD geometry (STEP, IGES, BRep) enabled")
else()
  message(STATUS "OpenCASCADE not used: CAD geometry disabled (AR3_WITH_OCCT=OFF)")
endif()

# The CGNS library (Debian's libcgns-dev): .cgns meshes (io/cgns.h). Optional,
# as OpenCASCADE: ON by default when found; without it .cgns is refused with a
# message and the rest builds and tests.
find_path(CGNS_INCLUDE_DIR cgnslib.h)
find_library(CGNS_LIBRARY cgns)
set(AR3_CGNS_FOUND OFF)
if(CGNS_INCLUDE_DIR AND CGNS_LIBRARY)
  set(AR3_CGNS_FOUND ON)
endif()
option(AR3_WITH_CGNS "Read and write CGNS meshes through the CGNS library" ${AR3_CGNS_FOUND})
set(AR3_HAVE_CGNS OFF)
if(AR3_WITH_CGNS)
  if(NOT AR3_CGNS_FOUND)
    message(FATAL_ERROR "AR3_WITH_CGNS is ON but the CGNS library was not found: install libcgns-dev "
                        "(scripts/install-deps.sh) or configure with -DAR3_WITH_CGNS=OFF")
  endif()
  set(AR3_HAVE_CGNS ON)
  add_library(ar3_cgns INTERFACE)
  target_include_directories(ar3_cgns SYSTEM INTERFACE ${CGNS_INCLUDE_DIR})
  target_link_libraries(ar3_cgns INTERFACE ${CGNS_LIBRARY})
  target_compile_definitions(ar3_cgns INTERFACE AR3_HAVE_CGNS)
  message(STATUS "CGNS library ${CGNS_LIBRARY}: .cgns meshes enabled")
else()
  message(STATUS "CGNS not used: .cgns meshes disabled (AR3_WITH_CGNS=OFF)")
endif()

# zlib (Debian's zlib1g-dev): zlib-compressed .vtu input (io/vtu_reader.h,
# compressor="vtkZLibDataCompressor"). Optional: ON when found; without it
# such files are refused with a message.
find_package(ZLIB)
option(AR3_WITH_ZLIB "Read zlib-compressed VTU files through zlib" ${ZLIB_FOUND})
set(AR3_HAVE_ZLIB OFF)
add_library(ar3_zlib INTERFACE)  # empty without zlib, so targets link it either way
if(AR3_WITH_ZLIB)
  if(NOT ZLIB_FOUND)
    message(FATAL_ERROR "AR3_WITH_ZLIB is ON but zlib was not found: install zlib1g-dev "
                        "(scripts/install-deps.sh) or configure with -DAR3_WITH_ZLIB=OFF")
  endif()
  set(AR3_HAVE_ZLIB ON)
  target_link_libraries(ar3_zlib INTERFACE ZLIB::ZLIB)
  target_compile_definitions(ar3_zlib INTERFACE AR3_HAVE_ZLIB)
  message(STATUS "zlib ${ZLIB_VERSION_STRING}: compressed .vtu input enabled")
else()
  message(STATUS "zlib not used: compressed .vtu input disabled (AR3_WITH_ZLIB=OFF)")
endif()

# TBB (Debian's libtbb-dev): the threads of the partitioned driver
# (parallel/partitioned_adapt.h). Optional: ON when found; without it the
# parts run on std::thread workers (the same parts, the same mesh).
find_package(TBB QUIET)
option(AR3_WITH_TBB "Run the parts of the partitioned driver as TBB tasks" ${TBB_FOUND})
set(AR3_HAVE_TBB OFF)
add_library(ar3_tbb INTERFACE)  # empty without TBB, so targets link it either way
if(AR3_WITH_TBB)
  if(NOT TBB_FOUND)
    message(FATAL_ERROR "AR3_WITH_TBB is ON but TBB was not found: install libtbb-dev "
                        "(scripts/install-deps.sh) or configure with -DAR3_WITH_TBB=OFF")
  endif()
  set(AR3_HAVE_TBB ON)
  target_link_libraries(ar3_tbb INTERFACE TBB::tbb)
  target_compile_definitions(ar3_tbb INTERFACE AR3_HAVE_TBB)
  message(STATUS "TBB ${TBB_VERSION}: the partitioned driver runs its parts as TBB tasks")
else()
  message(STATUS "TBB not used: the partitioned driver runs its parts on std::thread (AR3_WITH_TBB=OFF)")
endif()

# MPI (Debian's libopenmpi-dev, openmpi-bin): the program ar3-mpi, the parts
# of the partitioned driver on MPI ranks (parallel/mpi_adapt.h). Optional: ON
# when found; OFF builds everything else, and nothing else needs MPI.
find_package(MPI QUIET COMPONENTS CXX)
option(AR3_WITH_MPI "Build ar3-mpi, the partitioned driver on MPI ranks" ${MPI_CXX_FOUND})
set(AR3_HAVE_MPI OFF)
if(AR3_WITH_MPI)
  if(NOT MPI_CXX_FOUND)
    message(FATAL_ERROR "AR3_WITH_MPI is ON but MPI was not found: install libopenmpi-dev and openmpi-bin "
                        "(scripts/install-deps.sh) or configure with -DAR3_WITH_MPI=OFF")
  endif()
  set(AR3_HAVE_MPI ON)
  find_program(AR3_MPIEXEC NAMES mpirun mpiexec)
  message(STATUS "MPI ${MPI_CXX_VERSION}: ar3-mpi enabled (${AR3_MPIEXEC})")
else()
  message(STATUS "MPI not used: ar3-mpi not built (AR3_WITH_MPI=OFF)")
endif()

# ---- the header-only library -------------------------------------------------
add_library(Anisotropic_remeshing_3 INTERFACE)
add_library(Anisotropic_remeshing_3::Anisotropic_remeshing_3 ALIAS Anisotropic_remeshing_3)
target_compile_features(Anisotropic_remeshing_3 INTERFACE cxx_std_20)
target_include_directories(Anisotropic_remeshing_3 INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(Anisotropic_remeshing_3 INTERFACE Eigen3::Eigen CGAL::CGAL Threads::Threads
                      nlohmann_json::nlohmann_json)

install(TARGETS Anisotropic_remeshing_3 EXPORT Anisotropic_remeshing_3Targets)
install(DIRECTORY include/Anisotropic_remeshing_3 DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(EXPORT Anisotropic_remeshing_3Targets
  NAMESPACE Anisotropic_remeshing_3::
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Anisotropic_remeshing_3)
configure_package_config_file(cmake/Anisotropic_remeshing_3Config.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/Anisotropic_remeshing_3Config.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Anisotropic_remeshing_3)
write_basic_package_version_file(
  ${CMAKE_CURRENT_BINARY_DIR}/Anisotropic_remeshing_3ConfigVersion.cmake
  COMPATIBILITY SameMajorVersion ARCH_INDEPENDENT)
install(FILES
  ${CMAKE_CURRENT_BINARY_DIR}/Anisotropic_remeshing_3Config.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/Anisotropic_remeshing_3ConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/Anisotropic_remeshing_3)

# ---- warnings and sanitizers for our own targets ------------------------------
add_library(ar3_build_flags INTERFACE)
target_compile_options(ar3_build_flags INTERFACE -Wall -Wextra -Wno-unused-parameter)
if(AR3_SANITIZE)
  # -O1: the sanitizers' own advice, and the tests run several times faster
  # than at -O0 (doc/building.md); it comes after the build type's flags, so
  # a Debug build keeps its assertions and -g.
  target_compile_options(ar3_build_flags INTERFACE -O1 -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ar3_build_flags INTERFACE -fsanitize=address,undefined)
endif()

if(AR3_BUILD_TESTS)
  enable_testing()
endif()
if(AR3_BUILD_TOOLS)
  add_subdirectory(tools)
  if(AR3_HAVE_OCCT)
    target_link_libraries(ar3 PRIVATE ar3_occt)
  endif()
  if(AR3_HAVE_CGNS)
    target_link_libraries(ar3 PRIVATE ar3_cgns)
  endif()
  target_link_libraries(ar3 PRIVATE ar3_zlib ar3_tbb)
endif()
if(AR3_BUILD_EXAMPLES AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(AR3_BUILD_TESTS)
  add_subdirectory(test)
endif()
if(AR3_BUILD_FUZZERS)  # libFuzzer targets of the readers, clang only (fuzz/CMakeLists.txt, scripts/fuzz.sh)
  add_subdirectory(fuzz)
endif()
if(AR3_BUILD_BENCHMARKS AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/benchmark/CMakeLists.txt)
  add_subdirectory(benchmark)
endif()

# The reference manual (doc/Doxyfile; scripts/doc.sh does the same without CMake):
# `cmake --build build --target doc` -> build/doc/html/index.html; any Doxygen warning fails it.
find_program(AR3_DOXYGEN doxygen)
if(AR3_DOXYGEN)
  add_custom_target(doc
    COMMAND ${CMAKE_COMMAND} -E env AR3_DOC_OUTPUT=${CMAKE_CURRENT_BINARY_DIR}/doc ${AR3_DOXYGEN} doc/Doxyfile
    WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
    COMMENT "Reference manual (Doxygen) in ${CMAKE_CURRENT_BINARY_DIR}/doc/html"
    VERBATIM)
endif()
