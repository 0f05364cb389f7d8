# Benchmarks (built with -DAR3_BUILD_BENCHMARKS=ON; see doc/benchmarks.md).
# The shell protocol (ugawg_cube_linear.sh) runs the ar3 program; this one runs
# the same protocol on both backends in one process.
add_executable(ugawg_cube_linear_cgal ugawg_cube_linear_cgal.cpp)
target_link_libraries(ugawg_cube_linear_cgal PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
target_compile_definitions(ugawg_cube_linear_cgal PRIVATE AR3_DATA_DIR="${PROJECT_SOURCE_DIR}/data")

# Micro-benchmarks of the hot pieces (Google Benchmark, libbenchmark-dev).
find_package(benchmark QUIET)
if(benchmark_FOUND)
  add_executable(micro_benchmarks micro_benchmarks.cpp)
  target_link_libraries(micro_benchmarks PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags
                                                 benchmark::benchmark)
  target_include_directories(micro_benchmarks PRIVATE ${PROJECT_SOURCE_DIR}/test)
  if(TARGET ar3_occt)  # the CAD projection rows (TKPrim: primitives of their own)
    target_link_libraries(micro_benchmarks PRIVATE ar3_occt TKPrim)
    target_compile_definitions(micro_benchmarks PRIVATE AR3_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  endif()
else()
  message(STATUS "Google Benchmark not found: micro_benchmarks not built")
endif()
