find_package(GTest REQUIRED)
include(GoogleTest)

# Every test/<name>_test.cpp is one test program, named after the file it tests.
file(GLOB AR3_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
# The CAD geometry's tests need OpenCASCADE (AR3_WITH_OCCT).
set(AR3_OCCT_TESTS geometry_cad_geometry_3_test metric_fields_cad_surface_metric_test)
if(NOT AR3_HAVE_OCCT)
  foreach(name ${AR3_OCCT_TESTS})
    list(REMOVE_ITEM AR3_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  endforeach()
endif()
# The CGNS reader and writer's tests need the CGNS library (AR3_WITH_CGNS).
set(AR3_CGNS_TESTS io_cgns_test)
if(NOT AR3_HAVE_CGNS)
  foreach(name ${AR3_CGNS_TESTS})
    list(REMOVE_ITEM AR3_TEST_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/${name}.cpp)
  endforeach()
endif()
foreach(src ${AR3_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_build_flags ar3_zlib GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    AR3_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    AR3_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    AR3_BINARY="$<$<TARGET_EXISTS:ar3>:$<TARGET_FILE:ar3>>")
  if(name IN_LIST AR3_OCCT_TESTS)
    target_link_libraries(${name} PRIVATE ar3_occt)
  endif()
  if(name IN_LIST AR3_CGNS_TESTS)
    target_link_libraries(${name} PRIVATE ar3_cgns)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 1200)
endforeach()

# Scripted tests of the ar3 program and of the installed package.
file(GLOB AR3_SCRIPT_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.sh)
foreach(script ${AR3_SCRIPT_TESTS})
  get_filename_component(name ${script} NAME_WE)
  add_test(NAME ${name} COMMAND bash ${script} "$<$<TARGET_EXISTS:ar3>:$<TARGET_FILE:ar3>>" ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/${name}.work)
  # Many ar3 runs each: under the sanitizers (30-45x slower) more than ctest's
  # default 1500 s. A high cost makes `ctest -j` start these long serial runs
  # first, beside the unit tests, rather than last.
  set_tests_properties(${name} PROPERTIES TIMEOUT 3000 COST 10000)
endforeach()

# Compile-time concept check: a call of adapt() with a broken mesh type must
# fail to compile with Remeshable_mesh_3 in the first error line. Named
# *_compile_fail.sh so the *_test.sh loop above does not pick it up.
get_target_property(AR3_EIGEN_INCLUDES Eigen3::Eigen INTERFACE_INCLUDE_DIRECTORIES)
set(AR3_COMPILE_FAIL_INCLUDES)
foreach(dir ${AR3_EIGEN_INCLUDES} ${CGAL_INCLUDE_DIRS})
  list(APPEND AR3_COMPILE_FAIL_INCLUDES "-I${dir}")
endforeach()
add_test(NAME concepts_compile_fail
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/concepts_compile_fail.sh ${CMAKE_CXX_COMPILER} ${PROJECT_SOURCE_DIR}
                 ${CMAKE_CURRENT_BINARY_DIR}/concepts_compile_fail.work ${AR3_COMPILE_FAIL_INCLUDES})
set_tests_properties(concepts_compile_fail PROPERTIES TIMEOUT 300)
