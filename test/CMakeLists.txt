find_package(GTest REQUIRED)
include(GoogleTest)

# Every test/<name>_test.cpp tests one header, named after it. The sources are
# built into a few test programs, one per part of the library (doc/building.md,
# "The test programs"):
#   ar3_core_tests           Metric_3, Tet_mesh_3, predicates, validity, statistics, ...
#   ar3_io_tests             io_*_test.cpp
#   ar3_operators_tests      operators_*_test.cpp
#   ar3_metric_fields_tests  metric_fields_*_test.cpp
#   ar3_geometry_tests       geometry_*_test.cpp
#   ar3_cad_tests            the tests that need OpenCASCADE (*cad*_test.cpp)
#   ar3_engine_tests         the whole driver: adapt, loops, backends, layers, stress, soak
#   ar3_parallel_tests       parallel_*_test.cpp: frozen patches, parts (extract, merge), the partitioned driver
# With AR3_UNITY_TESTS (ON by default) the sources of a program are compiled
# together in unity batches: each of them parses CGAL, Eigen and our headers
# and instantiates the mesh, the metric algebra and the predicates once
# instead of once per file (measured: 2.4 times less compile time for the
# operators' tests, doc/building.md). The tests themselves, their names
# (Suite.Name) and what they check do not change; ctest runs each one in its
# own process as before.
option(AR3_UNITY_TESTS "Compile the test sources of each test program together (unity batches)" ON)

file(GLOB AR3_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)

# The driver's tests: each instantiates the engine for its own fields, so they
# share less and are batched two by two (the two cores build them side by side).
set(AR3_ENGINE_TESTS adapt_test adaptive_loop_test jobs_adapt_job_test backends_CGAL_triangulation_3_test boundary_layers_test
    degenerate_input_test soak_test stress_test)

function(ar3_test_group out name)
  if(name MATCHES "cad")
    set(${out} cad PARENT_SCOPE)
  elseif(name MATCHES "^io_")
    set(${out} io PARENT_SCOPE)
  elseif(name MATCHES "^operators_")
    set(${out} operators PARENT_SCOPE)
  elseif(name MATCHES "^metric_fields_")
    set(${out} metric_fields PARENT_SCOPE)
  elseif(name MATCHES "^geometry_")
    set(${out} geometry PARENT_SCOPE)
  elseif(name MATCHES "^parallel_")
    set(${out} parallel PARENT_SCOPE)
  elseif(name IN_LIST AR3_ENGINE_TESTS)
    set(${out} engine PARENT_SCOPE)
  else()
    set(${out} core PARENT_SCOPE)
  endif()
endfunction()

set(AR3_TEST_GROUPS)
foreach(src ${AR3_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  ar3_test_group(group ${name})
  # The CAD tests need OpenCASCADE (AR3_WITH_OCCT), the CGNS tests the CGNS library (AR3_WITH_CGNS).
  if(group STREQUAL "cad" AND NOT AR3_HAVE_OCCT)
    continue()
  endif()
  if(name MATCHES "cgns" AND NOT AR3_HAVE_CGNS)
    continue()
  endif()
  list(APPEND AR3_TEST_SOURCES_${group} ${src})
  list(APPEND AR3_TEST_GROUPS ${group})
endforeach()
list(REMOVE_DUPLICATES AR3_TEST_GROUPS)

foreach(group ${AR3_TEST_GROUPS})
  set(target ar3_${group}_tests)
  add_executable(${target} ${AR3_TEST_SOURCES_${group}})
  target_link_libraries(${target} PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags ar3_zlib ar3_tbb
                        GTest::gtest GTest::gtest_main)
  target_compile_definitions(${target} PRIVATE
    AR3_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    AR3_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AR3_BINARY="$<$<TARGET_EXISTS:ar3>:$<TARGET_FILE:ar3>>")
  if(AR3_SANITIZE)
    # The sanitizer pass is built at -O1 (__OPTIMIZE__ is defined): the long
    # randomized tests (stress, soak, full cycles) take their small size by this.
    target_compile_definitions(${target} PRIVATE AR3_TEST_SANITIZED)
  endif()
  if(group STREQUAL "cad")
    # TKPrim and TKBO: the tests build models of their own (a sphere cut by a box).
    target_link_libraries(${target} PRIVATE ar3_occt TKPrim TKBO)
  endif()
  if(group STREQUAL "io" AND AR3_HAVE_CGNS)
    target_link_libraries(${target} PRIVATE ar3_cgns)
  endif()
  if(AR3_UNITY_TESTS)
    if(group STREQUAL "engine")
      set(batch 2)
    else()
      set(batch 0)  # the whole program in one unity source
    endif()
    set_target_properties(${target} PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE ${batch})
    # GCC sees the second file of a batch as a header and warns that a test
    # fixture in its anonymous namespace has internal linkage: true, and meant.
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-subobject-linkage)
    endif()
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 120 PROPERTIES TIMEOUT 1200 LABELS "unit;${group}")
endforeach()

# Scripted tests of the ar3 program and of the installed package.
file(GLOB AR3_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.sh)
if(NOT AR3_HAVE_MPI OR NOT TARGET ar3-mpi)
  list(FILTER AR3_SCRIPT_TESTS EXCLUDE REGEX "/mpi_test\\.sh$")  # ar3-mpi is built with MPI only
endif()
if(AR3_SANITIZE)
  # It builds a consumer project with the installed package: a check of the
  # package's CMake files, run by the Release pass (as concepts_compile_fail).
  list(FILTER AR3_SCRIPT_TESTS EXCLUDE REGEX "/package_config_test\\.sh$")
endif()
foreach(script ${AR3_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  set(parts all)
  if(name STREQUAL "ar3_test")
    # ar3_test.sh runs in independent parts (its PART argument), so ctest -j
    # runs them side by side.
    set(parts core surfaces cad layers)
  endif()
  foreach(part ${parts})
    if(part STREQUAL "all")
      set(test_name ${name})
      set(part_argument)
    else()
      set(test_name ${name}.${part})
      set(part_argument ${part})
    endif()
    add_test(NAME ${test_name}
             COMMAND bash ${script} "$<$<TARGET_EXISTS:ar3>:$<TARGET_FILE:ar3>>" ${PROJECT_SOURCE_DIR}
                     ${CMAKE_CURRENT_BINARY_DIR}/${test_name}.work ${part_argument})
    # Many ar3 runs each. A high cost makes `ctest -j` start these long serial
    # runs first, beside the unit tests, rather than last.
    set_tests_properties(${test_name} PROPERTIES TIMEOUT 3000 COST 10000 LABELS "script")
  endforeach()
endforeach()

# test/include_layers_test.sh reads the headers only (no ar3 run): well under
# a second, so no head start over the unit tests.
set_tests_properties(include_layers_test PROPERTIES TIMEOUT 60 COST 1)

# ar3-mpi under mpirun (test/mpi_test.sh). CI runs as root, which OpenMPI
# refuses unless told; OpenMPI's own allocations are reported as leaks by
# LeakSanitizer (not ours: the sanitizer build keeps every other check on).
if(AR3_HAVE_MPI AND TARGET ar3-mpi)
  set_tests_properties(mpi_test PROPERTIES TIMEOUT 300 ENVIRONMENT
    "AR3_MPI=$<TARGET_FILE:ar3-mpi>;AR3_MPIEXEC=${AR3_MPIEXEC};OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;ASAN_OPTIONS=detect_leaks=0:halt_on_error=1")
endif()

# Compile-time concept check: a call of adapt() with a broken mesh type must
# fail to compile with Remeshable_mesh_3 in the first error line. Named
# *_compile_fail.sh so the *_test.sh loop above does not pick it up. A check
# of compile errors, not of running code: the Release pass runs it (GCC), the
# sanitizer pass (clang) leaves it out, to keep CI's time.
if(NOT AR3_SANITIZE)
  get_target_property(AR3_EIGEN_INCLUDES Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
  set(AR3_COMPILE_FAIL_INCLUDES)
  foreach(dir ${AR3_EIGEN_INCLUDES} ${CGAL_INCLUDE_DIRS})
    list(APPEND AR3_COMPILE_FAIL_INCLUDES "-I${dir}")
  endforeach()
  add_test(NAME concepts_compile_fail
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/concepts_compile_fail.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}
                   ${CMAKE_CURRENT_BINARY_DIR}/concepts_compile_fail.work ${AR3_COMPILE_FAIL_INCLUDES})
  set_tests_properties(concepts_compile_fail PROPERTIES TIMEOUT 300 LABELS "script")
endif()
