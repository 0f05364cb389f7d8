# libFuzzer targets for every file reader (issue 8, "Robustness").
#
# Built only with -DAR3_BUILD_FUZZERS=ON and clang (libFuzzer is part of
# clang's compiler-rt; GCC has no -fsanitize=fuzzer):
#
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DAR3_BUILD_FUZZERS=ON \
#         -DAR3_BUILD_TESTS=OFF -DAR3_BUILD_TOOLS=OFF -DAR3_BUILD_EXAMPLES=OFF
#   cmake --build build-fuzz -j2 --target fuzz_all
#   build-fuzz/fuzz/fuzz_medit_mesh fuzz/corpus/medit_mesh -max_total_time=60
#
# scripts/fuzz.sh does all of it for every target. Each target fuzz_<name>
# has its seed corpus in fuzz/corpus/<name>/.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "AR3_BUILD_FUZZERS needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()

set(AR3_FUZZ_TARGETS medit_mesh medit_meshb medit_sol medit_solb gmsh_ascii gmsh_binary geometry
                     ugrid_ascii ugrid_binary mapbc su2 vtu local_parameters)
set(AR3_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer -g)

# One program for all targets (fuzz_all.cpp: one compile instead of 13), and
# fuzz_<name> a symbolic link to it for each target: the program's name
# chooses the target. AR3_FUZZ_SEPARATE_TARGETS=ON builds one program per
# target instead (the same sources).
option(AR3_FUZZ_SEPARATE_TARGETS "one fuzz program per target instead of fuzz_all and its links" OFF)
if(AR3_FUZZ_SEPARATE_TARGETS)
  foreach(name ${AR3_FUZZ_TARGETS})
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_libraries(fuzz_${name} PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_zlib)
    target_compile_options(fuzz_${name} PRIVATE ${AR3_FUZZ_FLAGS} -Wall -Wextra -Wno-unused-parameter)
    target_link_options(fuzz_${name} PRIVATE ${AR3_FUZZ_FLAGS})
  endforeach()
  add_custom_target(fuzz_all)
  foreach(name ${AR3_FUZZ_TARGETS})
    add_dependencies(fuzz_all fuzz_${name})
  endforeach()
else()
  add_executable(fuzz_all fuzz_all.cpp)
  target_link_libraries(fuzz_all PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_zlib)
  target_compile_options(fuzz_all PRIVATE ${AR3_FUZZ_FLAGS} -Wall -Wextra -Wno-unused-parameter)
  target_link_options(fuzz_all PRIVATE ${AR3_FUZZ_FLAGS})
  foreach(name ${AR3_FUZZ_TARGETS})
    add_custom_command(TARGET fuzz_all POST_BUILD
                       COMMAND ${CMAKE_COMMAND} -E create_symlink fuzz_all fuzz_${name}
                       WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR} VERBATIM)
  endforeach()
endif()
