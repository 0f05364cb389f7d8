add_executable(adapt_to_analytic_metric adapt_to_analytic_metric.cpp)
target_link_libraries(adapt_to_analytic_metric PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_adapt_to_analytic_metric
         COMMAND adapt_to_analytic_metric ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh
                 ${CMAKE_CURRENT_BINARY_DIR}/shell-adapted.mesh)

add_executable(adaptive_loop adaptive_loop.cpp)
target_link_libraries(adaptive_loop PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
# Small in CI: complexity 300, 3 cycles per field.
add_test(NAME example_adaptive_loop
         COMMAND adaptive_loop ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh
                 ${CMAKE_CURRENT_BINARY_DIR}/adaptive_loop 300 3)
set_tests_properties(example_adaptive_loop PROPERTIES TIMEOUT 1200)
