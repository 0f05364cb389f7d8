add_executable(adapt_to_analytic_metric adapt_to_analytic_metric.cpp)
target_link_libraries(adapt_to_analytic_metric PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_adapt_to_analytic_metric
         COMMAND adapt_to_analytic_metric ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh
                 ${CMAKE_CURRENT_BINARY_DIR}/shell-adapted.mesh)

add_executable(adaptive_loop adaptive_loop.cpp)
target_link_libraries(adaptive_loop PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
# Small in CI (it also runs under the sanitizers): complexity 150, 2 cycles per field.
add_test(NAME example_adaptive_loop
         COMMAND adaptive_loop ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh
                 ${CMAKE_CURRENT_BINARY_DIR}/adaptive_loop-output 150 2)
set_tests_properties(example_adaptive_loop PROPERTIES TIMEOUT 1200)

# The mesh concept on a user's own arrays (examples/user_mesh.cpp): adapts the
# cube in the solver's arrays and exits non-zero unless the result is valid.
add_executable(user_mesh user_mesh.cpp)
target_link_libraries(user_mesh PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_user_mesh
         COMMAND user_mesh ${PROJECT_SOURCE_DIR}/data/cube-linear-00.mesh ${CMAKE_CURRENT_BINARY_DIR}/user-mesh-adapted.mesh)

# CGAL Mesh_3 then in-place adaptation of the C3t3 (the CGAL backend); exits
# non-zero unless the triangulation and the domain pass every check.
add_executable(mesh_3_then_adapt mesh_3_then_adapt.cpp)
target_link_libraries(mesh_3_then_adapt PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_mesh_3_then_adapt
         COMMAND mesh_3_then_adapt ${CMAKE_CURRENT_BINARY_DIR}/torus-adapted)

# Boundary layers layer by layer (examples/boundary_layers.cpp): 10 layers on
# the sphere in a box; exits non-zero unless the result is valid, the mesh
# away from the layers is the input's and every column edge is along grad phi.
add_executable(boundary_layers boundary_layers.cpp)
target_link_libraries(boundary_layers PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags)
add_test(NAME example_boundary_layers
         COMMAND boundary_layers ${PROJECT_SOURCE_DIR}/data/sphere-in-box.mesh 7
                 ${CMAKE_CURRENT_BINARY_DIR}/sphere-layers.vtu)
