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

# ---- the header-only library -------------------------------------------------
add_library(Anisotropic_remeshing_3 INTERFACE)
add_library(Anisotropic_remeshing_3::Anisotropic_remeshing_3 ALIAS Anisotropic_remeshing_3)
target_compile_features(Anisotropic_remeshing_3 INTERFACE cxx_std_20)
target_include_directories(Anisotropic_remeshing_3 INTERFACE
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(Anisotropic_remeshing_3 INTERFACE Eigen3::Eigen CGAL::CGAL Threads::Threads)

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
  target_compile_options(ar3_build_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer -fno-sanitize-recover=undefined)
  target_link_options(ar3_build_flags INTERFACE -fsanitize=address,undefined)
endif()

if(AR3_BUILD_TESTS)
  enable_testing()
endif()
if(AR3_BUILD_TOOLS)
  add_subdirectory(tools)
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
