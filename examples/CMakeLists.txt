add_executable(adapt_to_analytic_metric adapt_to_analytic_metric.cpp)
target_link_libraries(adapt_to_analytic_metric PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_adapt_to_analytic_metric
         COMMAND adapt_to_analytic_metric ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh
                 ${CMAKE_CURRENT_BINARY_DIR}/shell-adapted.mesh)
