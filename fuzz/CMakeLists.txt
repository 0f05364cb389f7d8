# libFuzzer targets for every file reader (issue 8, "Robustness").
#
# Built only with -DAR3_BUILD_FUZZERS=ON and clang (libFuzzer is part of
# clang's compiler-rt; GCC has no -fsanitize=fuzzer):
#
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DAR3_BUILD_FUZZERS=ON \
#         -DAR3_BUILD_TESTS=OFF -DAR3_BUILD_TOOLS=OFF -DAR3_BUILD_EXAMPLES=OFF
#   cmake --build build-fuzz -j2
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

foreach(name ${AR3_FUZZ_TARGETS})
  add_executable(fuzz_${name} fuzz_${name}.cpp)
  target_link_libraries(fuzz_${name} PRIVATE Anisotropic_remeshing_3::Anisotropic_remeshing_3 ar3_zlib)
  target_compile_options(fuzz_${name} PRIVATE ${AR3_FUZZ_FLAGS} -Wall -Wextra -Wno-unused-parameter)
  target_link_options(fuzz_${name} PRIVATE ${AR3_FUZZ_FLAGS})
endforeach()
