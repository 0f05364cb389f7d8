# Benchmarks (built with -DAR3_BUILD_BENCHMARKS=ON; see doc/benchmarks.md).
# The shell protocol (ugawg_cube_linear.sh) runs the ar3 program; this one runs
# the same protocol on both backends in one process.
add_executable(ugawg_cube_linear_cgal ugawg_cube_linear_cgal.cpp)
target_link_libraries(ugawg_cube_linear_cgal PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
target_compile_definitions(ugawg_cube_linear_cgal PRIVATE AR3_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
